//! What a struct's bytes hold: each number's place and encoding ([`Leaf`]), and a struct
//! flattened into them ([`Layout`]), as the schema's text gives them.

/// A number's encoding in a payload.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub(super) enum Prim {
    Bool,
    I8,
    I16,
    I32,
    I64,
    U8,
    U16,
    U32,
    U64,
    F32,
    F64,
}

impl Prim {
    /// The type of a struct member named `name`, `None` for `char` and struct types.
    pub(super) fn of(name: &str) -> Option<Prim> {
        Some(match name {
            "bool" => Prim::Bool,
            "int8" => Prim::I8,
            "int16" => Prim::I16,
            "int32" => Prim::I32,
            "int64" => Prim::I64,
            "uint8" => Prim::U8,
            "uint16" => Prim::U16,
            "uint32" => Prim::U32,
            "uint64" => Prim::U64,
            "float" | "float32" => Prim::F32,
            "double" | "float64" => Prim::F64,
            _ => return None,
        })
    }

    /// Its size, bytes.
    pub fn size(self) -> usize {
        match self {
            Prim::Bool | Prim::I8 | Prim::U8 => 1,
            Prim::I16 | Prim::U16 => 2,
            Prim::I32 | Prim::U32 | Prim::F32 => 4,
            Prim::I64 | Prim::U64 | Prim::F64 => 8,
        }
    }

    pub(super) fn signed(self) -> bool {
        matches!(self, Prim::I8 | Prim::I16 | Prim::I32 | Prim::I64)
    }

    pub(super) fn is_integer(self) -> bool {
        !matches!(self, Prim::F32 | Prim::F64)
    }
}

/// A bit-field inside its storage: the lowest bit and the width.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub(super) struct Bits {
    pub shift: u8,
    pub width: u8,
}

/// Where one number sits in a struct's bytes.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub(super) struct Leaf {
    /// Byte offset of the number (or of a bit-field's storage).
    pub at: usize,
    /// Its encoding (a bit-field's storage type).
    pub prim: Prim,
    /// The bits of a bit-field.
    pub bits: Option<Bits>,
}

impl Leaf {
    /// The number in `bytes`, which hold at least `at + size` bytes.
    #[inline]
    pub fn read(&self, bytes: &[u8]) -> f64 {
        let at = self.at;
        macro_rules! le {
            ($t:ty) => {
                <$t>::from_le_bytes(
                    bytes[at..at + std::mem::size_of::<$t>()]
                        .try_into()
                        .expect("size"),
                )
            };
        }
        if let Some(bits) = self.bits {
            let raw = match self.prim.size() {
                1 => u64::from(bytes[at]),
                2 => u64::from(le!(u16)),
                4 => u64::from(le!(u32)),
                _ => le!(u64),
            };
            let field = (raw >> bits.shift) & mask(bits.width);
            return if self.prim.signed() && field >> (bits.width - 1) == 1 {
                // Sign-extend: shift the field's top bit to the word's top and back.
                let unused = 64 - u32::from(bits.width);
                (((field << unused) as i64) >> unused) as f64
            } else {
                field as f64
            };
        }
        match self.prim {
            Prim::Bool => f64::from(u8::from(bytes[at] != 0)),
            Prim::I8 => f64::from(bytes[at] as i8),
            Prim::U8 => f64::from(bytes[at]),
            Prim::I16 => f64::from(le!(i16)),
            Prim::U16 => f64::from(le!(u16)),
            Prim::I32 => f64::from(le!(i32)),
            Prim::U32 => f64::from(le!(u32)),
            Prim::I64 => le!(i64) as f64,
            Prim::U64 => le!(u64) as f64,
            Prim::F32 => f64::from(le!(f32)),
            Prim::F64 => le!(f64),
        }
    }
}

fn mask(width: u8) -> u64 {
    if width >= 64 {
        u64::MAX
    } else {
        (1u64 << width) - 1
    }
}

/// A struct flattened: its size and its numeric leaves by path, in schema order.
#[derive(Debug, Clone, PartialEq)]
pub(super) struct Layout {
    /// The struct's size, bytes.
    pub size: usize,
    /// Every number in it: its path (`translation.x`, `arr[1]`) and where it is.
    pub leaves: Vec<(String, Leaf)>,
}

impl Layout {
    /// The leaf at `path`.
    pub fn leaf(&self, path: &str) -> Option<Leaf> {
        self.leaves.iter().find(|(p, _)| p == path).map(|&(_, l)| l)
    }

    /// The paths of its leaves, for messages.
    pub fn paths(&self) -> Vec<String> {
        self.leaves.iter().map(|(p, _)| p.clone()).collect()
    }
}
