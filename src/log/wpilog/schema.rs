//! Struct schemas as WPILib's `struct.adoc` defines them (`double x;double y`, nested struct
//! types, fixed arrays, enums, bit-fields), read from the text a log carries, and flattened
//! into the numeric leaves a field path names (`translation.x`, `arr[2]`).

use std::collections::HashMap;

use super::layout::Layout;
use super::pack::{Member, Packer, Pushed};
use crate::error::WpilogProblem;

/// The struct schemas of a log, by struct name, flattened on first use.
#[derive(Debug, Default)]
pub(super) struct Schemas {
    texts: HashMap<String, String>,
    layouts: HashMap<String, Layout>,
    /// Structs the log defines twice with different texts: which records were written
    /// under which cannot be told, so they are not decoded.
    redefined: std::collections::HashSet<String>,
}

/// How deep structs may nest (a cycle in the schemas stops here).
const DEPTH: usize = 32;

impl Schemas {
    /// `text` is the schema of struct `name`; the same text again changes nothing, another
    /// one marks the struct redefined.
    pub fn add(&mut self, name: &str, text: String) {
        if self.texts.get(name).is_some_and(|t| *t != text) {
            self.redefined.insert(name.to_owned());
        }
        self.texts.insert(name.to_owned(), text);
        self.layouts.remove(name);
    }

    /// The struct names the log has a schema for, sorted.
    pub fn names(&self) -> Vec<String> {
        let mut names: Vec<String> = self.texts.keys().cloned().collect();
        names.sort();
        names
    }

    /// The layout of struct `name`.
    pub fn layout(&mut self, name: &str) -> Result<&Layout, WpilogProblem> {
        if self.redefined.contains(name) {
            return Err(WpilogProblem::BadSchema {
                name: name.into(),
                why: "the log defines it twice, differently: which records follow which \
                      cannot be told"
                    .into(),
            });
        }
        if !self.layouts.contains_key(name) {
            let layout = self.flatten(name, 0)?;
            self.layouts.insert(name.to_owned(), layout);
        }
        Ok(&self.layouts[name])
    }

    fn flatten(&self, name: &str, depth: usize) -> Result<Layout, WpilogProblem> {
        let Some(text) = self.texts.get(name) else {
            return Err(WpilogProblem::UnknownStruct {
                name: name.to_owned(),
                known: self.names(),
            });
        };
        if depth > DEPTH {
            return Err(WpilogProblem::BadSchema {
                name: name.to_owned(),
                why: format!("structs nest deeper than {DEPTH} (a cycle?)"),
            });
        }
        let bad = |why: String| WpilogProblem::BadSchema {
            name: name.to_owned(),
            why,
        };
        let mut packer = Packer::default();
        for decl in text.split(';').map(str::trim).filter(|d| !d.is_empty()) {
            let member = Member::parse(decl).map_err(|why| bad(format!("'{decl}': {why}")))?;
            packer
                .push(&member, |inner| self.flatten(inner, depth + 1))
                .map_err(|e| match e {
                    Pushed::Bad(why) => bad(format!("'{decl}': {why}")),
                    Pushed::Inner(problem) => problem,
                })?;
        }
        Ok(packer.done())
    }
}

#[cfg(test)]
mod tests {
    use super::super::layout::Prim;
    use super::*;

    fn schemas(defs: &[(&str, &str)]) -> Schemas {
        let mut s = Schemas::default();
        for (name, text) in defs {
            s.add(name, (*text).to_owned());
        }
        s
    }

    fn at(layout: &Layout) -> Vec<(&str, usize)> {
        layout
            .leaves
            .iter()
            .map(|(p, l)| (p.as_str(), l.at))
            .collect()
    }

    #[test]
    fn a_struct_defined_twice_differently_is_not_decoded() {
        let mut same = schemas(&[("P", "double x;double y"), ("P", "double x;double y")]);
        assert!(same.layout("P").is_ok());
        let mut two = schemas(&[("P", "double x;double y"), ("P", "double y;double x")]);
        let e = two.layout("P").unwrap_err().to_string();
        assert!(e.contains("defines it twice, differently"), "{e}");
    }

    #[test]
    fn wpilibs_pose2d_schema_nests_by_name() {
        let mut s = schemas(&[
            ("Pose2d", "Translation2d translation;Rotation2d rotation"),
            ("Translation2d", "double x;double y"),
            ("Rotation2d", "double value"),
        ]);
        let pose = s.layout("Pose2d").unwrap();
        assert_eq!(pose.size, 24);
        assert_eq!(
            at(pose),
            [
                ("translation.x", 0),
                ("translation.y", 8),
                ("rotation.value", 16)
            ]
        );
    }

    #[test]
    fn the_specs_layouts_come_out_as_written() {
        // struct.adoc: `char c; Inner s; bool b` with Inner `int16 i; int8 x` is 5 bytes.
        let mut s = schemas(&[
            ("Outer", "char c; Inner s; bool b;"),
            ("Inner", "int16 i;int8 x"),
        ]);
        let outer = s.layout("Outer").unwrap();
        assert_eq!(outer.size, 5);
        assert_eq!(at(outer), [("s.i", 1), ("s.x", 3), ("b", 4)]);
        let mut s = schemas(&[("A", " double arr[ 4 ] ;; enum {a=1, b=2,} int8 val ")]);
        let a = s.layout("A").unwrap();
        assert_eq!(a.size, 33);
        assert_eq!(a.leaf("arr[3]").unwrap().at, 24);
        assert_eq!(a.leaf("val").unwrap().prim, Prim::I8);
    }

    #[test]
    fn bit_fields_pack_as_the_spec_shows() {
        // `int16 a:4; uint16 b:5; bool c:1; int16 d:7` is 4 bytes: bbbbaaaa 000000cb 0ddddddd 0.
        let mut s = schemas(&[("B", "int16 a:4; uint16 b:5; bool c:1; int16 d:7")]);
        let b = s.layout("B").unwrap();
        assert_eq!(b.size, 4);
        let bytes = [0b1011_0101u8, 0b0000_0011, 0b0010_0001, 0];
        let read = |p: &str| b.leaf(p).unwrap().read(&bytes);
        assert_eq!(read("a"), 5.0);
        assert_eq!(read("b"), 0b11011 as f64);
        assert_eq!(read("c"), 1.0);
        assert_eq!(read("d"), 33.0);
        // d is a signed 7-bit field: its top bit set reads negative.
        assert_eq!(b.leaf("d").unwrap().read(&[0, 0, 0b0100_0001, 0]), -63.0);
        // `int8 a:4; int16 b:4` is 3 bytes; `bool a:1; bool b:1; int8 c:2` 1 byte.
        assert_eq!(
            schemas(&[("C", "int8 a:4;int16 b:4")])
                .layout("C")
                .unwrap()
                .size,
            3
        );
        let mut s = schemas(&[("D", "bool a:1;bool b:1;int8 c:2")]);
        let d = s.layout("D").unwrap();
        assert_eq!(d.size, 1);
        // A signed bit-field reads negative: c = 0b11 is -1.
        assert_eq!(d.leaf("c").unwrap().read(&[0b1110]), -1.0);
        assert_eq!(
            schemas(&[("E", "bool a:1;bool b:1;int16 c:2")])
                .layout("E")
                .unwrap()
                .size,
            3
        );
    }

    #[test]
    fn every_integer_and_float_reads_little_endian() {
        let mut s = schemas(&[(
            "N",
            "int8 a;uint8 b;int16 c;uint16 d;int32 e;uint32 f;int64 g;uint64 h;float i;double j;bool k",
        )]);
        let n = s.layout("N").unwrap().clone();
        let mut bytes = vec![];
        bytes.extend((-2i8).to_le_bytes());
        bytes.extend(200u8.to_le_bytes());
        bytes.extend((-300i16).to_le_bytes());
        bytes.extend(60000u16.to_le_bytes());
        bytes.extend((-70000i32).to_le_bytes());
        bytes.extend(4_000_000_000u32.to_le_bytes());
        bytes.extend((-5_000_000_000i64).to_le_bytes());
        bytes.extend(9_000_000_000u64.to_le_bytes());
        bytes.extend(1.5f32.to_le_bytes());
        bytes.extend((-2.25f64).to_le_bytes());
        bytes.push(1);
        assert_eq!(n.size, bytes.len());
        let got: Vec<f64> = n.leaves.iter().map(|(_, l)| l.read(&bytes)).collect();
        assert_eq!(
            got,
            [
                -2.0, 200.0, -300.0, 60000.0, -70000.0, 4e9, -5e9, 9e9, 1.5, -2.25, 1.0
            ]
        );
    }

    #[test]
    fn bad_schemas_are_named() {
        let mut s = schemas(&[
            ("P", "Missing m"),
            ("Q", "double"),
            ("R", "R r"),
            ("S", "double v:3"),
        ]);
        assert_eq!(
            s.layout("P").unwrap_err(),
            WpilogProblem::UnknownStruct {
                name: "Missing".into(),
                known: vec!["P".into(), "Q".into(), "R".into(), "S".into()]
            }
        );
        // Nested arrays multiply: 1000 × 1000 doubles is refused, not laid out.
        let mut big = schemas(&[
            ("Big", "Row r[1000]"),
            ("Row", "double v[1000]"),
            ("Huge", "char c[18446744073709551615]; char d[2]"),
        ]);
        assert_eq!(big.layout("Row").unwrap().leaves.len(), 1000);
        for name in ["Big", "Huge"] {
            assert!(
                matches!(
                    big.layout(name).unwrap_err(),
                    WpilogProblem::BadSchema { .. }
                ),
                "{name}"
            );
        }
        for name in ["Q", "R", "S"] {
            assert!(
                matches!(s.layout(name).unwrap_err(), WpilogProblem::BadSchema { .. }),
                "{name}"
            );
        }
    }
}
