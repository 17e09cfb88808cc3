//! Two folders of golden files paired by relative path, the way snapshot tests keep one
//! expected file per output: every file of either folder, at any depth, is one entry.

use std::fs;
use std::io::{self, Read};
use std::path::{Path, PathBuf};

/// Folders nested deeper than this are refused: a link that points back up would otherwise
/// be followed forever.
const MAX_DEPTH: usize = 64;

/// Which folder has a file.
#[non_exhaustive]
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub enum Sides {
    /// Both: the two files are compared.
    Both,
    /// The expected folder only (the output is missing).
    ExpectedOnly,
    /// The actual folder only (a new output, with no golden file yet).
    ActualOnly,
}

/// How a file is compared.
#[non_exhaustive]
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub enum Kind {
    /// Cell by cell ([`super::compare`]), its fields delimited by the byte given: `.csv`
    /// files (comma) and `.tsv` files (tab).
    Table(u8),
    /// Byte for byte: any other file (a plot, a JSON summary).
    Bytes,
}

impl Kind {
    /// The kind of the file at `path`, from its extension.
    pub fn of(path: &Path) -> Kind {
        match path.extension().and_then(|e| e.to_str()) {
            Some(e) if e.eq_ignore_ascii_case("csv") => Kind::Table(b','),
            Some(e) if e.eq_ignore_ascii_case("tsv") => Kind::Table(b'\t'),
            _ => Kind::Bytes,
        }
    }
}

/// One relative path of either folder.
#[derive(Debug, Clone, PartialEq, Eq)]
pub struct Entry {
    /// The path below both folders.
    pub path: PathBuf,
    /// Which folders have it.
    pub sides: Sides,
}

/// Every file below `expected` and below `actual`, paired by relative path and sorted by it.
/// Folders themselves are not entries: an empty folder on one side is no difference.
pub fn pair(expected: &Path, actual: &Path) -> io::Result<Vec<Entry>> {
    let mut e = Vec::new();
    let mut a = Vec::new();
    walk(expected, Path::new(""), 0, &mut e)?;
    walk(actual, Path::new(""), 0, &mut a)?;
    e.sort();
    a.sort();
    let mut entries = Vec::with_capacity(e.len().max(a.len()));
    let (mut e, mut a) = (e.into_iter().peekable(), a.into_iter().peekable());
    loop {
        let sides = match (e.peek(), a.peek()) {
            (None, None) => return Ok(entries),
            (Some(x), Some(y)) if x == y => Sides::Both,
            (Some(x), Some(y)) if x < y => Sides::ExpectedOnly,
            (Some(_), None) => Sides::ExpectedOnly,
            _ => Sides::ActualOnly,
        };
        let path = match sides {
            Sides::Both => {
                a.next();
                e.next()
            }
            Sides::ExpectedOnly => e.next(),
            Sides::ActualOnly => a.next(),
        };
        entries.extend(path.map(|path| Entry { path, sides }));
    }
}

/// Appends the files below `root/rel` to `files`, as paths relative to `root`.
fn walk(root: &Path, rel: &Path, depth: usize, files: &mut Vec<PathBuf>) -> io::Result<()> {
    let dir = root.join(rel);
    if depth > MAX_DEPTH {
        return Err(io::Error::other(format!(
            "{}: folders nested more than {MAX_DEPTH} deep (a link back up?)",
            dir.display()
        )));
    }
    let entries = fs::read_dir(&dir)
        .map_err(|e| io::Error::new(e.kind(), format!("{}: cannot list: {e}", dir.display())))?;
    for entry in entries {
        let entry = entry?;
        let path = rel.join(entry.file_name());
        // Followed through links: a linked file is compared as the file it points to.
        if fs::metadata(entry.path()).is_ok_and(|m| m.is_dir()) {
            walk(root, &path, depth + 1, files)?;
        } else {
            files.push(path);
        }
    }
    Ok(())
}

/// Whether two streams hold the same bytes.
pub fn same_bytes(mut expected: impl Read, mut actual: impl Read) -> io::Result<bool> {
    let (mut be, mut ba) = (vec![0; 1 << 16], vec![0; 1 << 16]);
    loop {
        let n = fill(&mut expected, &mut be)?;
        let m = fill(&mut actual, &mut ba)?;
        if be[..n] != ba[..m] {
            return Ok(false);
        }
        if n < be.len() {
            return Ok(true);
        }
    }
}

/// Reads until `buf` is full or the stream ends; the bytes read.
fn fill(r: &mut impl Read, buf: &mut [u8]) -> io::Result<usize> {
    let mut n = 0;
    while n < buf.len() {
        match r.read(&mut buf[n..]) {
            Ok(0) => break,
            Ok(k) => n += k,
            Err(e) if e.kind() == io::ErrorKind::Interrupted => {}
            Err(e) => return Err(e),
        }
    }
    Ok(n)
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn files_pair_by_relative_path_at_any_depth() {
        let dir = tempfile::tempdir().unwrap();
        let (e, a) = (dir.path().join("e"), dir.path().join("a"));
        for (root, files) in [
            (
                &e,
                &["x.csv", "sub/y.csv", "sub/deep/z.svg", "gone.csv"][..],
            ),
            (&a, &["x.csv", "sub/y.csv", "sub/deep/z.svg", "new.tsv"][..]),
        ] {
            for f in files {
                let p = root.join(f);
                fs::create_dir_all(p.parent().unwrap()).unwrap();
                fs::write(p, "t\n0\n").unwrap();
            }
        }
        fs::create_dir_all(a.join("empty")).unwrap();
        let found: Vec<(String, Sides)> = pair(&e, &a)
            .unwrap()
            .into_iter()
            .map(|x| (x.path.display().to_string(), x.sides))
            .collect();
        let want = [
            ("gone.csv", Sides::ExpectedOnly),
            ("new.tsv", Sides::ActualOnly),
            ("sub/deep/z.svg", Sides::Both),
            ("sub/y.csv", Sides::Both),
            ("x.csv", Sides::Both),
        ];
        assert_eq!(found, want.map(|(p, s)| (p.to_string(), s)));
        assert_eq!(Kind::of(Path::new("new.tsv")), Kind::Table(b'\t'));
        assert_eq!(Kind::of(Path::new("a/X.CSV")), Kind::Table(b','));
        assert_eq!(Kind::of(Path::new("sub/deep/z.svg")), Kind::Bytes);
    }

    #[test]
    fn same_bytes_sees_a_difference_past_the_first_buffer() {
        let long = vec![7u8; 200_000];
        assert!(same_bytes(&long[..], &long[..]).unwrap());
        let mut other = long.clone();
        other[150_000] = 8;
        assert!(!same_bytes(&long[..], &other[..]).unwrap());
        assert!(!same_bytes(&long[..], &long[..199_999]).unwrap());
        assert!(same_bytes(&b""[..], &b""[..]).unwrap());
    }
}
