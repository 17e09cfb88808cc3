//! The README's figures are what its plot commands draw: every command in backticks that
//! writes a shipped image (`omnidrive … | omnidrive plot … -o docs/NAME.svg`), run after the
//! README's own commands that write its inputs, gives the shipped file byte for byte; and
//! every shipped image is drawn by one.

mod common;

use common::*;

use std::path::Path;

/// The README's commands in backticks that plot into `docs/`.
fn figure_commands(readme: &str) -> Vec<&str> {
    readme
        .match_indices("`omnidrive ")
        .map(|(at, _)| {
            let command = &readme[at + 1..];
            &command[..command.find('`').expect("a closing backtick")]
        })
        .filter(|c| c.contains("omnidrive plot") && c.contains(" -o docs/"))
        .collect()
}

/// The file a command writes with `-o`.
fn written(command: &str) -> Option<&str> {
    let words: Vec<&str> = command.split_whitespace().collect();
    let k = words.iter().position(|w| *w == "-o")?;
    words.get(k + 1).copied()
}

/// The README's `$ omnidrive …` line that writes `name` with `-o`.
fn writer<'a>(readme: &'a str, name: &str) -> &'a str {
    readme
        .lines()
        .filter_map(|l| l.strip_prefix("$ "))
        .find(|c| !c.contains(" | ") && written(c) == Some(name))
        .unwrap_or_else(|| panic!("no README command writes {name}"))
}

/// Runs `command` (`omnidrive …`, stages joined by ` | `) in `dir`, first running the README's
/// commands that write the CSV files it reads and `dir` lacks; returns its standard output.
fn run(readme: &str, dir: &Path, command: &str) -> Vec<u8> {
    for input in command.split_whitespace().filter(|w| w.ends_with(".csv")) {
        if Some(input) != written(command) && !dir.join(input).exists() {
            run(readme, dir, writer(readme, input));
        }
    }
    let mut piped: Option<Vec<u8>> = None;
    for stage in command.split(" | ") {
        let args: Vec<&str> = stage
            .strip_prefix("omnidrive ")
            .unwrap_or_else(|| panic!("not an omnidrive command: {stage}"))
            .split(' ')
            .collect();
        let out = omnidrive(dir, &args, piped.as_deref());
        assert!(out.status.success(), "{stage}: {}", text(&out.stderr));
        piped = Some(out.stdout);
    }
    piped.unwrap_or_default()
}

#[test]
fn the_readme_plot_commands_draw_the_shipped_images_byte_for_byte() {
    let readme = std::fs::read_to_string(root().join("README.md")).unwrap();
    let commands = figure_commands(&readme);
    assert!(!commands.is_empty(), "no figure command in the README");
    let dir = tempfile::tempdir().unwrap();
    std::os::unix::fs::symlink(root().join("robots"), dir.path().join("robots")).unwrap();
    std::fs::create_dir(dir.path().join("docs")).unwrap();
    let mut drawn = Vec::new();
    for command in &commands {
        let image = written(command).expect("-o docs/…");
        run(&readme, dir.path(), command);
        let made = std::fs::read(dir.path().join(image)).unwrap();
        let shipped = std::fs::read(root().join(image)).unwrap();
        assert!(
            made == shipped,
            "{image} is not what the README's command draws: `{command}`"
        );
        // The README shows the image it draws.
        assert!(readme.contains(&format!("]({image})")), "{image} not shown");
        drawn.push(image.to_string());
    }
    for entry in std::fs::read_dir(root().join("docs")).unwrap() {
        let name = format!("docs/{}", entry.unwrap().file_name().to_string_lossy());
        if name.ends_with(".svg") {
            assert!(drawn.contains(&name), "no README command draws {name}");
        }
    }
}
