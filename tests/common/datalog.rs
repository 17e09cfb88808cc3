//! A WPILib data log written byte by byte, for the tests of the readers (each test crate
//! uses part of it, hence the allowance).
#![allow(dead_code)]

/// A data log written here: the header, then records with the shortest lengths that fit.
pub struct Log(pub Vec<u8>);

impl Log {
    pub fn new() -> Log {
        let mut bytes = b"WPILOG".to_vec();
        bytes.extend(0x0100u16.to_le_bytes());
        bytes.extend(3u32.to_le_bytes());
        bytes.extend(b"abc");
        Log(bytes)
    }

    pub fn record(&mut self, id: u32, micros: u64, payload: &[u8]) -> &mut Log {
        let len = |v: u64| (1..8).find(|&n| v < 1u64 << (8 * n)).unwrap_or(8);
        let (li, ls, lt) = (
            len(u64::from(id)).min(4),
            len(payload.len() as u64).min(4),
            len(micros),
        );
        self.0
            .push(((li - 1) | ((ls - 1) << 2) | ((lt - 1) << 4)) as u8);
        self.0.extend(&id.to_le_bytes()[..li]);
        self.0.extend(&(payload.len() as u32).to_le_bytes()[..ls]);
        self.0.extend(&micros.to_le_bytes()[..lt]);
        self.0.extend(payload);
        self
    }

    pub fn start(&mut self, id: u32, name: &str, kind: &str) -> &mut Log {
        let mut p = vec![0u8];
        p.extend(id.to_le_bytes());
        for text in [name, kind, "{\"source\":\"test\"}"] {
            p.extend((text.len() as u32).to_le_bytes());
            p.extend(text.as_bytes());
        }
        self.record(0, 0, &p)
    }

    pub fn finish(&mut self, id: u32) -> &mut Log {
        let mut p = vec![1u8];
        p.extend(id.to_le_bytes());
        self.record(0, 0, &p)
    }

    pub fn metadata(&mut self, id: u32) -> &mut Log {
        let mut p = vec![2u8];
        p.extend(id.to_le_bytes());
        p.extend(2u32.to_le_bytes());
        p.extend(b"{}");
        self.record(0, 0, &p)
    }

    pub fn double(&mut self, id: u32, micros: u64, v: f64) -> &mut Log {
        self.record(id, micros, &v.to_le_bytes())
    }

    pub fn bytes(&self) -> Vec<u8> {
        self.0.clone()
    }
}
