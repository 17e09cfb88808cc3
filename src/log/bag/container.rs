//! The MCAP container: a file mapped into memory (its pages are the kernel's, not the heap,
//! so a multi-GB bag costs no more memory than the chunk being read), its channels, and its
//! messages streamed chunk by chunk; and rosbag2 folders (metadata.yaml naming the files).

use std::collections::BTreeMap;
use std::fs::File;
use std::path::Path;

use mcap::McapError;
use mcap::read::{Summary, parse_record};
use mcap::records::{Record, op};
use memmap2::Mmap;
use serde::Deserialize;

use super::records::{self, Unpacker, message, walk};
use crate::error::{BagError, BagProblem};

/// What an MCAP file starts (and ends) with.
const MAGIC: &[u8] = mcap::MAGIC;

/// One `.mcap` file, mapped.
pub struct Source {
    /// Its name inside a rosbag2 folder (for errors), None for a bag of one file.
    pub name: Option<String>,
    /// The file's bytes; None for an empty file, which cannot be mapped.
    map: Option<Mmap>,
    /// How many bytes are read: all but a cut-off record at the end.
    end: usize,
    /// The report of a file cut short, read up to its last whole record.
    pub damage: Option<BagError>,
    /// Its channels.
    pub channels: BTreeMap<u16, Channel>,
    /// Its summary, when it indexes every message: then only the chunks holding a wanted
    /// channel are decompressed.
    summary: Option<Summary>,
}

/// One channel of a file: a topic, its type and encodings, and its messages' count and span.
#[derive(Debug, Clone, PartialEq)]
pub struct Channel {
    /// The topic.
    pub topic: String,
    /// The schema's name (the message type) and encoding; None without a schema.
    pub schema: Option<(String, String)>,
    /// The messages' encoding (`cdr`).
    pub message_encoding: String,
    /// The order the file first names it in.
    pub order: usize,
    /// Messages.
    pub count: u64,
    /// First and last log time, ns.
    pub span: Option<(u64, u64)>,
    /// Its messages, in the order they are read (the file's, chunk by chunk), are in
    /// log-time order: then they can be aligned as they are read, with no sort.
    pub in_order: bool,
}

impl std::fmt::Debug for Source {
    fn fmt(&self, f: &mut std::fmt::Formatter<'_>) -> std::fmt::Result {
        f.debug_struct("Source")
            .field("name", &self.name)
            .field("end", &self.end)
            .field("damage", &self.damage)
            .field("channels", &self.channels)
            .finish()
    }
}

impl Source {
    /// Maps the file at `path` and reads its channels (from the summary section when it
    /// has one, else by reading it through).
    pub fn open(path: &Path, name: Option<String>) -> Result<Source, BagError> {
        let mut source = Source::read(path).map_err(|e| match &name {
            Some(n) => e.in_file(n.clone()),
            None => e,
        })?;
        source.name = name;
        Ok(source)
    }

    /// [`Source::open`], without the name.
    fn read(path: &Path) -> Result<Source, BagError> {
        let file = File::open(path).map_err(|e| io_error(path, &e))?;
        let length = file.metadata().map_err(|e| io_error(path, &e))?.len();
        let map = if length == 0 {
            None
        } else {
            // SAFETY: the map is only read. A bag changed by another process while it is read
            // gives wrong bytes, as any reader would, never memory unsafety in safe code reading
            // a &[u8] beyond what the kernel maps (the length is fixed at mapping).
            Some(unsafe { Mmap::map(&file) }.map_err(|e| io_error(path, &e))?)
        };
        let mut source = Source {
            name: None,
            map,
            end: 0,
            damage: None,
            channels: BTreeMap::new(),
            summary: None,
        };
        source.check_ends()?;
        source.read_channels()?;
        Ok(source)
    }

    /// The whole file.
    fn whole(&self) -> &[u8] {
        self.map.as_deref().unwrap_or(&[])
    }

    /// The records read: the file after its start magic, up to its last whole record.
    fn data(&self) -> &[u8] {
        &self.whole()[MAGIC.len()..self.end]
    }

    /// An error in this file.
    pub fn locate(&self, e: BagError) -> BagError {
        match &self.name {
            Some(n) if e.file.is_none() => e.in_file(n.clone()),
            _ => e,
        }
    }

    /// Checks the start magic, and the end magic: a file without it was cut short, and is
    /// read up to the end of its last whole record.
    fn check_ends(&mut self) -> Result<(), BagError> {
        let whole = self.whole();
        if !whole.starts_with(MAGIC) {
            return Err(BagError::new(BagProblem::NotMcap {
                found: whole[..whole.len().min(8)].to_vec(),
            }));
        }
        let length = whole.len();
        if length >= 2 * MAGIC.len() && whole.ends_with(MAGIC) {
            self.end = length;
            return Ok(());
        }
        // Records are an opcode, a u64 length and that many bytes: walk them to the last one
        // that ends inside the file.
        let mut at = MAGIC.len();
        while let Some(head) = whole.get(at..at + 9) {
            let len = u64::from_le_bytes(head[1..9].try_into().expect("8 bytes"));
            match (at as u64 + 9).checked_add(len) {
                Some(next) if next <= length as u64 => at = next as usize,
                _ => break,
            }
        }
        self.end = at;
        self.damage = Some(BagError::new(BagProblem::Truncated {
            kept: at as u64,
            length: length as u64,
        }));
        Ok(())
    }

    /// The channels, their message counts and spans.
    fn read_channels(&mut self) -> Result<(), BagError> {
        if self.damage.is_none()
            && let Ok(Some(summary)) = Summary::read(self.whole())
            && let Some(channels) = from_summary(&summary, self.whole())
        {
            self.channels = channels;
            self.summary = Some(summary);
            return Ok(());
        }
        let mut schemas: BTreeMap<u16, (String, String)> = BTreeMap::new();
        let mut channels = BTreeMap::new();
        let mut last: BTreeMap<u16, u64> = BTreeMap::new();
        let data = self.placed(self.data());
        walk(&mut Unpacker::default(), data, |opcode, body| {
            match opcode {
                op::SCHEMA | op::CHANNEL => match parse_record(opcode, body).map_err(container)? {
                    Record::Schema { header, .. } => {
                        schemas.insert(header.id, (header.name, header.encoding));
                    }
                    Record::Channel(c) => {
                        let order = channels.len();
                        channels.entry(c.id).or_insert(Channel {
                            topic: c.topic,
                            schema: schemas.get(&c.schema_id).cloned(),
                            message_encoding: c.message_encoding,
                            order,
                            count: 0,
                            span: None,
                            in_order: true,
                        });
                    }
                    _ => {}
                },
                op::MESSAGE => {
                    let (id, t, _) = message(body)?;
                    if let Some(c) = channels.get_mut(&id) {
                        c.count += 1;
                        c.span = Some(c.span.map_or((t, t), |(a, b)| (a.min(t), b.max(t))));
                        c.in_order &= last.insert(id, t).is_none_or(|l| l <= t);
                    }
                }
                _ => {}
            }
            Ok(())
        })?;
        self.channels = channels;
        Ok(())
    }

    /// The runs of whole records that hold the messages of the channels `wanted` picks (by
    /// id), in file order, each to be read apart by [`records::walk`]: with a summary, only
    /// the chunks that hold a wanted channel; else the whole data section, in runs of about
    /// [`RUN`] bytes.
    pub fn pieces<S>(&self, wanted: &BTreeMap<u16, S>) -> Vec<&[u8]> {
        let Some(summary) = &self.summary else {
            return records::runs(self.data(), RUN);
        };
        let whole = self.whole();
        summary
            .chunk_indexes
            .iter()
            .filter(|i| {
                i.message_index_offsets
                    .keys()
                    .any(|id| wanted.contains_key(id))
            })
            .map(|i| {
                let start = usize::try_from(i.chunk_start_offset).unwrap_or(usize::MAX);
                let end =
                    start.saturating_add(usize::try_from(i.chunk_length).unwrap_or(usize::MAX));
                // In range: from_summary checked every chunk index.
                whole.get(start..end).unwrap_or(&[])
            })
            .collect()
    }

    /// [`Source::pieces`] as byte ranges of the file (empty pieces left out), to be read one
    /// at a time by [`Source::piece`].
    pub fn piece_ranges<S>(&self, wanted: &BTreeMap<u16, S>) -> Vec<std::ops::Range<usize>> {
        self.pieces(wanted)
            .into_iter()
            .filter(|p| !p.is_empty())
            .map(|p| {
                let (start, p) = self.placed(p);
                start..start + p.len()
            })
            .collect()
    }

    /// `piece` (of this file's bytes: [`Source::pieces`]) with the byte of the file it
    /// starts at, for its errors to name.
    pub fn placed<'a>(&self, piece: &'a [u8]) -> (usize, &'a [u8]) {
        let at = (piece.as_ptr() as usize).saturating_sub(self.whole().as_ptr() as usize);
        (at, piece)
    }

    /// The bytes of a range of [`Source::piece_ranges`].
    pub fn piece(&self, range: std::ops::Range<usize>) -> &[u8] {
        &self.whole()[range]
    }

    /// The messages of the channels `wanted` picks (by id, with a slot each; the others are
    /// skipped, undecoded), each with its log time, in file order, on this thread.
    pub fn messages<S: Copy>(
        &self,
        wanted: &BTreeMap<u16, S>,
        mut each: impl FnMut(S, u64, &[u8]) -> Result<(), BagError>,
    ) -> Result<(), BagError> {
        let mut unpacker = Unpacker::default();
        for piece in self.pieces(wanted) {
            records::messages(&mut unpacker, self.placed(piece), wanted, &mut each)?;
        }
        Ok(())
    }
}

/// The size of the runs a file without a summary is read in: small beside a file, large
/// beside a record.
const RUN: usize = 1 << 16;

/// The channels of a file with a summary whose statistics and message indexes give every
/// channel's count and span without reading a chunk; None when the summary lacks them.
fn from_summary(summary: &Summary, whole: &[u8]) -> Option<BTreeMap<u16, Channel>> {
    let stats = summary.stats.as_ref()?;
    let mut spans: BTreeMap<u16, (u64, u64)> = BTreeMap::new();
    let mut indexed: BTreeMap<u16, u64> = BTreeMap::new();
    // Per channel: the log time of its last message in the order they are read (chunk by
    // chunk as the summary lists them, by offset within a chunk), and whether the times rose.
    let mut last: BTreeMap<u16, (u64, bool)> = BTreeMap::new();
    for index in &summary.chunk_indexes {
        let end = index.chunk_start_offset.checked_add(index.chunk_length)?;
        if end > whole.len() as u64 || index.message_index_offsets.is_empty() {
            return None;
        }
        for (&id, &offset) in &index.message_index_offsets {
            if !summary.channels.contains_key(&id) {
                return None;
            }
            let entries = message_index(whole, id, offset)?;
            *indexed.entry(id).or_default() += entries.len() as u64;
            let Some(&(first, _)) = entries.first() else {
                continue;
            };
            let (mut earliest, mut latest) = (first, first);
            let (previous, in_order) = last.entry(id).or_insert((0, true));
            let mut times = |entries: &mut dyn Iterator<Item = u64>| {
                for t in entries {
                    earliest = earliest.min(t);
                    latest = latest.max(t);
                    *in_order &= *previous <= t;
                    *previous = t;
                }
            };
            if entries.is_sorted_by_key(|&(_, offset)| offset) {
                times(&mut entries.iter().map(|&(t, _)| t));
            } else {
                let mut sorted = entries.clone();
                sorted.sort_by_key(|&(_, offset)| offset);
                times(&mut sorted.iter().map(|&(t, _)| t));
            }
            spans
                .entry(id)
                .and_modify(|s| *s = (s.0.min(earliest), s.1.max(latest)))
                .or_insert((earliest, latest));
        }
    }
    let mut channels = BTreeMap::new();
    for (order, (id, c)) in summary
        .channels
        .iter()
        .collect::<BTreeMap<_, _>>()
        .into_iter()
        .enumerate()
    {
        let count = stats.channel_message_counts.get(id).copied().unwrap_or(0);
        let span = spans.get(id).copied();
        if indexed.get(id).copied().unwrap_or(0) != count {
            // Messages outside chunks are not indexed: read the file through instead.
            return None;
        }
        channels.insert(
            *id,
            Channel {
                topic: c.topic.clone(),
                schema: c
                    .schema
                    .as_ref()
                    .map(|s| (s.name.clone(), s.encoding.clone())),
                message_encoding: c.message_encoding.clone(),
                order,
                count,
                span,
                in_order: last.get(id).is_none_or(|&(_, in_order)| in_order),
            },
        );
    }
    Some(channels)
}

/// The entries (log time, offset in the chunk) of the message index record at `offset` of
/// `whole`, for channel `id`; None when it is no such record (the file is then read through,
/// as when its summary lacks indexes). The record is read in place: it is 16 bytes a message,
/// and the mcap crate's reader of it was most of opening an indexed bag.
fn message_index(whole: &[u8], id: u16, offset: u64) -> Option<Vec<(u64, u64)>> {
    let at = usize::try_from(offset).ok()?;
    let head = whole.get(at..at.checked_add(9)?)?;
    if head[0] != op::MESSAGE_INDEX {
        return None;
    }
    let len = usize::try_from(u64::from_le_bytes(head[1..9].try_into().ok()?)).ok()?;
    let body = whole.get(at + 9..(at + 9).checked_add(len)?)?;
    let channel = u16::from_le_bytes(body.get(0..2)?.try_into().ok()?);
    let size = u32::from_le_bytes(body.get(2..6)?.try_into().ok()?) as usize;
    let records = body.get(6..6usize.checked_add(size)?)?;
    if channel != id || !size.is_multiple_of(16) {
        return None;
    }
    let word = |b: &[u8]| u64::from_le_bytes(b.try_into().expect("8 bytes"));
    Some(
        records
            .chunks_exact(16)
            .map(|e| (word(&e[..8]), word(&e[8..])))
            .collect(),
    )
}

/// The MCAP reader's error as ours.
fn container(e: McapError) -> BagError {
    BagError::new(match e {
        McapError::UnsupportedCompression(codec) => BagProblem::Compression { codec },
        McapError::BadMagic => BagProblem::Container("bad magic inside the file".into()),
        e => BagProblem::Container(e.to_string()),
    })
}

/// An I/O error on `path`.
fn io_error(path: &Path, e: &std::io::Error) -> BagError {
    BagError::new(BagProblem::Io(format!("{}: {e}", path.display())))
}

/// A rosbag2 folder's metadata.yaml, the parts read.
#[derive(Debug, Deserialize)]
struct Metadata {
    rosbag2_bagfile_information: Information,
}

/// `rosbag2_bagfile_information`.
#[derive(Debug, Deserialize)]
struct Information {
    storage_identifier: String,
    relative_file_paths: Vec<String>,
}

/// The `.mcap` files of the rosbag2 folder `dir`, in the order its metadata lists them.
pub fn folder_files(dir: &Path) -> Result<Vec<(std::path::PathBuf, String)>, BagError> {
    let meta = dir.join("metadata.yaml");
    let text = match std::fs::read_to_string(&meta) {
        Ok(text) => text,
        Err(e) if e.kind() == std::io::ErrorKind::NotFound => {
            return Err(BagError::new(BagProblem::NoMetadata));
        }
        Err(e) => return Err(io_error(&meta, &e)),
    };
    let info = serde_yaml::from_str::<Metadata>(&text)
        .map_err(|e| BagError::new(BagProblem::Metadata(e.to_string())))?
        .rosbag2_bagfile_information;
    if info.storage_identifier != "mcap" {
        return Err(BagError::new(BagProblem::Storage {
            found: info.storage_identifier,
        }));
    }
    if info.relative_file_paths.is_empty() {
        return Err(BagError::new(BagProblem::Metadata(
            "relative_file_paths lists no file".into(),
        )));
    }
    // A bag's files are its own: a path out of its folder (`../x.mcap`, `/x.mcap`) is not
    // followed.
    if let Some(name) = info.relative_file_paths.iter().find(|name| {
        Path::new(name)
            .components()
            .any(|c| !matches!(c, std::path::Component::Normal(_)))
    }) {
        return Err(BagError::new(BagProblem::Metadata(format!(
            "relative_file_paths names '{name}', which is not a file inside the bag's folder"
        ))));
    }
    Ok(info
        .relative_file_paths
        .into_iter()
        .map(|name| (dir.join(&name), name))
        .collect())
}
