//! A struct schema's declarations laid out one after another (`struct.adoc`'s data layout:
//! no padding, little-endian, adjacent bit-fields of one width packed from the lowest bit),
//! with bounds that keep a hostile schema from asking for billions of numbers.

use super::layout::{Bits, Layout, Leaf, Prim};
use crate::error::WpilogProblem;

/// The most numbers a struct may hold: nested arrays multiply, and a hostile schema of a
/// few bytes could otherwise ask for billions.
const LEAVES: usize = 1 << 16;
/// The largest struct: a record's payload size is a 32-bit number.
const SIZE: usize = u32::MAX as usize;

/// `count` items of `size` bytes after `size_so_far`, if that stays within [`SIZE`].
fn grown(size_so_far: usize, count: usize, size: usize) -> Result<usize, Pushed> {
    count
        .checked_mul(size)
        .and_then(|n| n.checked_add(size_so_far))
        .filter(|&n| n <= SIZE)
        .ok_or_else(|| Pushed::Bad(format!("larger than {SIZE} bytes")))
}

/// That `leaves` numbers are not too many.
fn few(leaves: usize) -> Result<(), Pushed> {
    if leaves > LEAVES {
        return Err(Pushed::Bad(format!("more than {LEAVES} numbers")));
    }
    Ok(())
}

/// One declaration of a schema: `double x`, `int8 a[4]`, `enum {a=1} uint8 m:3`.
#[derive(Debug, Clone, PartialEq, Eq)]
pub(super) struct Member<'a> {
    kind: &'a str,
    name: &'a str,
    count: Option<usize>,
    bits: Option<u8>,
}

impl<'a> Member<'a> {
    pub(super) fn parse(decl: &'a str) -> Result<Member<'a>, String> {
        let mut rest = decl;
        let has_enum = if let Some(after) = rest.strip_prefix("enum") {
            rest = after.trim_start();
            if !rest.starts_with('{') {
                return Err("'enum' without '{…}'".into());
            }
            true
        } else {
            rest.starts_with('{')
        };
        if has_enum {
            let close = rest.find('}').ok_or("an enum without its '}'")?;
            rest = rest[close + 1..].trim_start();
        }
        let split = rest
            .find(char::is_whitespace)
            .ok_or("a type without a member name")?;
        let (kind, tail) = (&rest[..split], rest[split..].trim());
        let number = |s: &str, what: &str| -> Result<usize, String> {
            s.trim()
                .parse::<usize>()
                .map_err(|_| format!("{what} '{}' is not a whole number", s.trim()))
        };
        let (name, count, bits) = if let Some(open) = tail.find('[') {
            let inner = tail[open + 1..]
                .strip_suffix(']')
                .ok_or("an array size without its ']'")?;
            (
                tail[..open].trim(),
                Some(number(inner, "array size")?),
                None,
            )
        } else if let Some(colon) = tail.find(':') {
            let width = number(&tail[colon + 1..], "bit-field width")?;
            let width = u8::try_from(width).map_err(|_| "bit-field too wide".to_string())?;
            (tail[..colon].trim(), None, Some(width))
        } else {
            (tail, None, None)
        };
        if name.is_empty() || name.contains(char::is_whitespace) {
            return Err(format!("'{name}' is not a member name"));
        }
        if has_enum && !Prim::of(kind).is_some_and(Prim::is_integer) {
            return Err(format!("an enum of type '{kind}' (integers only)"));
        }
        Ok(Member {
            kind,
            name,
            count,
            bits,
        })
    }
}

pub(super) enum Pushed {
    /// The declaration is wrong: why.
    Bad(String),
    /// A nested struct cannot be laid out.
    Inner(WpilogProblem),
}

/// Lays out members one after another, packing adjacent bit-fields as `struct.adoc` says.
#[derive(Debug, Default)]
pub(super) struct Packer {
    size: usize,
    leaves: Vec<(String, Leaf)>,
    /// The open bit-field storage: its type, offset and the bits used.
    open: Option<(Prim, usize, u8)>,
}

impl Packer {
    pub(super) fn push(
        &mut self,
        m: &Member<'_>,
        inner: impl Fn(&str) -> Result<Layout, WpilogProblem>,
    ) -> Result<(), Pushed> {
        let prim = Prim::of(m.kind);
        if let Some(width) = m.bits {
            let prim = prim
                .filter(|p| p.is_integer())
                .ok_or_else(|| Pushed::Bad(format!("a bit-field of type '{}'", m.kind)))?;
            return self.bitfield(m.name, prim, width);
        }
        self.open = None;
        let count = m.count.unwrap_or(1);
        let path = |k: usize| match m.count {
            Some(_) => format!("{}[{k}]", m.name),
            None => m.name.to_owned(),
        };
        if let Some(prim) = prim {
            let size = grown(self.size, count, prim.size())?;
            few(self.leaves.len().saturating_add(count))?;
            for k in 0..count {
                let at = self.size + k * prim.size();
                self.leaves.push((
                    path(k),
                    Leaf {
                        at,
                        prim,
                        bits: None,
                    },
                ));
            }
            self.size = size;
        } else if m.kind == "char" {
            // Text: no number to read, so no leaf.
            self.size = grown(self.size, count, 1)?;
        } else {
            let layout = inner(m.kind).map_err(Pushed::Inner)?;
            let size = grown(self.size, count, layout.size)?;
            few(self
                .leaves
                .len()
                .saturating_add(count.saturating_mul(layout.leaves.len())))?;
            for k in 0..count {
                let base = self.size + k * layout.size;
                for (p, leaf) in &layout.leaves {
                    let leaf = Leaf {
                        at: base + leaf.at,
                        ..*leaf
                    };
                    self.leaves.push((format!("{}.{p}", path(k)), leaf));
                }
            }
            self.size = size;
        }
        Ok(())
    }

    fn bitfield(&mut self, name: &str, prim: Prim, width: u8) -> Result<(), Pushed> {
        let bits = 8 * prim.size() as u8;
        if width == 0 || width > bits || (prim == Prim::Bool && width != 1) {
            return Err(Pushed::Bad(format!("{width} bits do not fit its type")));
        }
        // A bool joins any open storage it fits; an integer only one of its own width.
        let fits = |&(open, _, used): &(Prim, usize, u8)| {
            (prim == Prim::Bool || open.size() == prim.size())
                && used + width <= 8 * open.size() as u8
        };
        let (storage, at, used) = match self.open.filter(fits) {
            Some(open) => open,
            None => {
                let storage = if prim == Prim::Bool { Prim::U8 } else { prim };
                let at = self.size;
                self.size = grown(self.size, 1, storage.size())?;
                (storage, at, 0)
            }
        };
        // The storage's signedness is the member's own (a bool or uint reads unsigned).
        let as_read = match (prim, storage.size()) {
            (Prim::Bool, 1) => Prim::U8,
            (Prim::Bool, 2) => Prim::U16,
            (Prim::Bool, 4) => Prim::U32,
            (Prim::Bool, _) => Prim::U64,
            _ => prim,
        };
        self.leaves.push((
            name.to_owned(),
            Leaf {
                at,
                prim: as_read,
                bits: Some(Bits { shift: used, width }),
            },
        ));
        self.open = Some((storage, at, used + width));
        Ok(())
    }

    pub(super) fn done(self) -> Layout {
        Layout {
            size: self.size,
            leaves: self.leaves,
        }
    }
}
