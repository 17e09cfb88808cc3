//! Random and mutated inputs to both parsers and the whole conversion: the result is a valid
//! conversion or a clean error, never a panic, never NaN or inf in the output.

use omnidrive::{Converter, Options, PathOptions, Robot, Stencil};
use proptest::prelude::*;

const ROBOTS: [&str; 4] = [
    include_str!("../robots/kiwi.yaml"),
    include_str!("../robots/omni4.yaml"),
    include_str!("../robots/mecanum.yaml"),
    include_str!("../robots/mixed.yaml"),
];

/// The first lines of the shipped examples, one per form.
fn paths() -> Vec<String> {
    [
        include_str!("../trajectories/s_curve.csv"),
        include_str!("../trajectories/strafe_twist.csv"),
        include_str!("../trajectories/arc_body_twist.csv"),
        include_str!("../trajectories/spin.csv"),
    ]
    .iter()
    .map(|t| t.lines().take(25).map(|l| format!("{l}\n")).collect())
    .collect()
}

#[derive(Debug, Clone)]
enum Mutation {
    Delete { at: usize, len: usize },
    DuplicateLine(usize),
    SwapFields(usize, usize),
    Splice { at: usize, text: String },
}

fn mutation() -> impl Strategy<Value = Mutation> {
    let number = prop_oneof![
        any::<f64>().prop_map(|v| format!("{v:?}")),
        Just("1e-320".to_string()),
        Just("-0".to_string()),
        Just("1e308".to_string()),
        Just("nan".to_string()),
        Just(",".to_string()),
        Just("\n".to_string()),
        Just(": ".to_string()),
        Just("\u{ff}".to_string()),
    ];
    prop_oneof![
        (any::<usize>(), 1..4usize).prop_map(|(at, len)| Mutation::Delete { at, len }),
        any::<usize>().prop_map(Mutation::DuplicateLine),
        (any::<usize>(), any::<usize>()).prop_map(|(a, b)| Mutation::SwapFields(a, b)),
        (any::<usize>(), number).prop_map(|(at, text)| Mutation::Splice { at, text }),
    ]
}

fn apply(text: &str, m: &Mutation) -> String {
    let boundary = |at: usize| {
        let mut at = at % (text.len() + 1);
        while !text.is_char_boundary(at) {
            at -= 1;
        }
        at
    };
    match m {
        Mutation::Delete { at, len } => {
            let a = boundary(*at);
            let b = boundary((a + len).min(text.len()));
            format!("{}{}", &text[..a], &text[b.max(a)..])
        }
        Mutation::DuplicateLine(k) => {
            let lines: Vec<&str> = text.lines().collect();
            if lines.is_empty() {
                return text.to_string();
            }
            let k = k % lines.len();
            let mut out: Vec<&str> = lines.clone();
            out.insert(k, lines[k]);
            out.join("\n") + "\n"
        }
        Mutation::SwapFields(a, b) => {
            let mut lines: Vec<String> = text.lines().map(String::from).collect();
            if let Some(first) = lines.first_mut() {
                let mut fields: Vec<&str> = first.split(',').collect();
                let n = fields.len();
                fields.swap(a % n, b % n);
                *first = fields.join(",");
            }
            lines.join("\n") + "\n"
        }
        Mutation::Splice { at, text: insert } => {
            let a = boundary(*at);
            format!("{}{}{}", &text[..a], insert, &text[a..])
        }
    }
}

/// Converts and checks the output for non-finite numbers.
fn convert_cleanly(robot: &Robot, path: &[u8], options: Options) {
    let mut out = Vec::new();
    if Converter::new(robot, options)
        .unwrap()
        .run(path, &mut out)
        .is_ok()
    {
        let text = String::from_utf8(out).expect("output is UTF-8");
        for line in text.lines().skip(1) {
            for field in line.split(',') {
                let v: f64 = field.parse().expect("output fields are numbers");
                assert!(v.is_finite(), "non-finite output {field} in {line}");
            }
        }
    }
}

// 256 cases each by default; PROPTEST_CASES=50000 for a long run.
proptest! {

    #[test]
    fn random_bytes_never_panic(bytes in prop::collection::vec(any::<u8>(), 0..400)) {
        let _ = Robot::from_yaml(&String::from_utf8_lossy(&bytes));
        let robot = Robot::from_yaml(ROBOTS[2]).unwrap();
        convert_cleanly(&robot, &bytes, Options::default());
    }

    #[test]
    fn mutated_robot_files_load_or_fail_cleanly(
        which in 0..4usize,
        mutations in prop::collection::vec(mutation(), 1..4),
    ) {
        let text = mutations.iter().fold(ROBOTS[which].to_string(), |t, m| apply(&t, m));
        if let Ok(robot) = Robot::from_yaml(&text) {
            convert_cleanly(&robot, paths()[0].as_bytes(), Options::default());
        }
    }

    #[test]
    fn mutated_trajectories_convert_or_fail_cleanly(
        which in 0..4usize,
        robot in 0..4usize,
        window in prop_oneof![Just((3usize, 2usize)), Just((5, 3)), Just((7, 2))],
        mutations in prop::collection::vec(mutation(), 1..5),
    ) {
        let text = mutations.iter().fold(paths()[which].clone(), |t, m| apply(&t, m));
        let robot = Robot::from_yaml(ROBOTS[robot]).unwrap();
        let stencil = Stencil::new(window.0, window.1).unwrap();
        let options = Options { path: PathOptions { stencil, ..PathOptions::default() }, ..Options::default() };
        convert_cleanly(&robot, text.as_bytes(), options);
    }
}

proptest! {
    #![proptest_config(ProptestConfig::with_cases(48))]

    /// Mutated paths through `retime` (robots with limits, with and without motors): a timing
    /// or a clean error; a timing has finite numbers, strictly increasing times from 0, and
    /// passes the limit check.
    #[test]
    fn mutated_paths_retime_or_fail_cleanly(
        which in 0..4usize,
        robot in prop_oneof![Just(1usize), Just(4)],
        rate in prop_oneof![Just(None), Just(Some(20.0)), Just(Some(100.0))],
        mutations in prop::collection::vec(mutation(), 0..4),
    ) {
        let text = mutations.iter().fold(paths()[which].clone(), |t, m| apply(&t, m));
        let yaml = if robot == 4 { include_str!("../robots/omni4_dc.yaml") } else { ROBOTS[robot] };
        let robot = Robot::from_yaml(yaml).unwrap();
        // Timed at the input's poses first; resampled only when that gives at most 20 000
        // rows (a mutated path may take days, and 10 M rows in debug take minutes).
        let timed = |rate: Option<f64>| {
            let options = omnidrive::retime::RetimeOptions { rate, ..Default::default() };
            let mut out = Vec::new();
            omnidrive::retime::retime(&robot, text.as_bytes(), &mut out, options)
                .ok()
                .map(|summary| (summary, out))
        };
        let mut runs = Vec::new();
        if let Some((summary, out)) = timed(None) {
            runs.push(out);
            if let Some(r) = rate.filter(|r| summary.duration * r <= 20_000.0)
                && let Some((_, out)) = timed(Some(r))
            {
                runs.push(out);
            }
        }
        for out in runs {
            let csv = String::from_utf8(out).expect("UTF-8");
            let mut last = -1.0;
            for line in csv.lines().skip(1) {
                let v: Vec<f64> = line.split(',').map(|f| f.parse().expect("numbers")).collect();
                prop_assert!(v.iter().all(|x| x.is_finite()), "{line}");
                prop_assert!(v[0] > last, "t not increasing at {line}");
                last = v[0];
            }
            let c = Converter::new(&robot, Options::default()).unwrap();
            let report = omnidrive::check::check_limits(&robot, &c, csv.as_bytes()).unwrap();
            prop_assert!(report.within_limits, "retime output breaks a limit");
        }
    }
}
