//! ROS 2 bags: `.mcap` files and rosbag2 folders (metadata.yaml and its `.mcap` files), the
//! messages decoded from CDR; and bags written from our results (wheel joint states,
//! odometry).
//!
//! - `container`: the MCAP file mapped, its channels, its messages chunk by chunk; rosbag2
//!   folders. `records`: the data section's records walked in place.
//! - [`messages`]: the message types as serde structs; `cdr`: their bytes ([`decode`],
//!   [`encode`]).
//! - `pick`: which number of which message a [`Want`] names.
//! - `wanted`: a wanted topic's numbers as they are read; `read`: the wanted topics read
//!   from every file, on two threads.
//! - `write`: bags of our results.
//!
//! Message types read: nav_msgs/msg/Path, nav_msgs/msg/Odometry,
//! geometry_msgs/msg/PoseStamped, geometry_msgs/msg/TwistStamped, geometry_msgs/msg/Twist,
//! sensor_msgs/msg/JointState, sensor_msgs/msg/Imu.

mod cdr;
mod container;
mod joints;
pub mod messages;
mod pick;
mod read;
mod records;
mod streamed;
mod wanted;
mod write;

use std::collections::BTreeMap;
use std::path::Path;

pub use cdr::{decode, encode};
use container::Source;
use messages::{Kind, PathMsg};
use wanted::{Wanted, ns};

use super::{Inventory, Item, Series, Stamp, Want};
pub use crate::error::READ_TYPES;
use crate::error::{BagError, BagProblem, Result};

pub use write::{
    JOINT_STATE_DEFINITION, JointRow, ODOM_TOPIC, ODOMETRY_DEFINITION, OdomRow, WHEELS_TOPIC,
    write_joint_states, write_odometry,
};

/// A bag opened for reading: one `.mcap` file or a rosbag2 folder.
#[derive(Debug)]
pub struct Bag {
    /// Its files, in the order the metadata lists them.
    sources: Vec<Source>,
}

impl Bag {
    /// Opens the `.mcap` file or rosbag2 folder at `path`. A file cut short is read up to its
    /// last whole record, and reported by [`Bag::damage`].
    pub fn open(path: &Path) -> Result<Bag> {
        let sources = if path.is_dir() {
            container::folder_files(path)?
                .into_iter()
                .map(|(file, name)| Source::open(&file, Some(name)))
                .collect::<std::result::Result<Vec<_>, _>>()?
        } else {
            vec![Source::open(path, None)?]
        };
        Ok(Bag { sources })
    }

    /// What the bag was read despite: files cut short (each read up to its last whole
    /// record), one report each, for the caller to pass on.
    pub fn damage(&self) -> Vec<&BagError> {
        self.sources
            .iter()
            .filter_map(|s| s.damage.as_ref())
            .collect()
    }

    /// The bag's topics: name, message type, count, first and last log time (from the
    /// summary section when the file has one, else by reading it through once, at
    /// [`Bag::open`]).
    pub fn inventory(&self) -> Result<Inventory> {
        let mut items: Vec<Item> = Vec::new();
        for source in &self.sources {
            let mut channels: Vec<_> = source.channels.values().collect();
            channels.sort_by_key(|c| c.order);
            for c in channels {
                let span = c.span.map(|(a, b)| (ns(a), ns(b)));
                match items.iter_mut().find(|i| i.name == c.topic) {
                    Some(item) => {
                        item.count += c.count;
                        item.span = match (item.span, span) {
                            (Some((a, b)), Some((c, d))) => Some((a.min(c), b.max(d))),
                            (s, None) | (None, s) => s,
                        };
                    }
                    None => items.push(Item {
                        name: c.topic.clone(),
                        kind: c
                            .schema
                            .as_ref()
                            .map_or_else(|| "(no schema)".to_string(), |s| s.0.clone()),
                        count: c.count,
                        span,
                    }),
                }
            }
        }
        Ok(Inventory {
            kind: "ROS 2 bag",
            items,
        })
    }

    /// The series `wants` name, timed by `stamp`. Only the wanted topics' messages are
    /// decoded; the others are skipped by channel. Times are in increasing order: messages
    /// are taken in log-time order (sorted when the file's chunks are not), and with header
    /// stamps a stamp out of order or repeated in a topic is an error at that message.
    pub fn series(&self, wants: &[Want], stamp: Stamp) -> Result<Vec<Series>> {
        let Plan {
            mut topics,
            slots,
            signals,
        } = self.plan(wants)?;
        read::read(&self.sources, &mut topics)?;
        // Each topic's times once; each column is one want's, so it is moved out, not copied.
        let timed = topics
            .iter()
            .map(|w| w.times(stamp))
            .collect::<Result<Vec<_>>>()?;
        let mut out = Vec::with_capacity(wants.len());
        for ((want, signal), (t, p)) in wants.iter().zip(signals).zip(slots) {
            let (times, order) = &timed[t];
            let column = std::mem::take(&mut topics[t].values[p]);
            let values = match order {
                Some(order) => order.iter().map(|&i| column[i]).collect(),
                None => column,
            };
            out.push(Series {
                ours: want.ours.clone(),
                signal,
                times: times.clone(),
                values,
                radians: topics[t].is_yaw(p),
            });
        }
        Ok(out)
    }

    /// Which topic and which of its numbers each of `wants` reads: the topics' types and
    /// the picks checked, nothing read yet.
    fn plan(&self, wants: &[Want]) -> Result<Plan> {
        let mut topics: Vec<Wanted> = Vec::new();
        let mut slots = Vec::with_capacity(wants.len());
        let mut signals = Vec::with_capacity(wants.len());
        for want in wants {
            let full = self.joint_shorthand(want);
            let want = full.as_ref().unwrap_or(want);
            signals.push(want.signal.clone());
            let (topic, _) = pick::split(&want.signal);
            let kind = self.kind(topic)?;
            let pick = pick::pick(want, kind, topic)?;
            let t = match topics.iter().position(|w| w.topic == topic) {
                Some(t) => t,
                None => {
                    topics.push(Wanted::new(topic, kind));
                    topics.len() - 1
                }
            };
            slots.push((t, topics[t].add(pick)));
        }
        for w in &mut topics {
            if self.in_log_order(&w.topic) {
                w.claim_order();
            }
        }
        Ok(Plan {
            topics,
            slots,
            signals,
        })
    }

    /// True when the bag says (by its message indexes, or by the walk that read a bag
    /// without them) that the messages of `topic`, as they are read (file by file, chunk by
    /// chunk), are in log-time order: one channel per file, its messages in order, and each
    /// file's after the previous one's. Then they can be aligned as they are read; and one
    /// that is not is an error, the indexes not matching the messages.
    fn in_log_order(&self, topic: &str) -> bool {
        let mut last: Option<u64> = None;
        for source in &self.sources {
            let mut channels = source.channels.values().filter(|c| c.topic == topic);
            let Some(c) = channels.next() else {
                continue;
            };
            if channels.next().is_some() || !c.in_order {
                return false;
            }
            if let Some((first, end)) = c.span {
                if last.is_some_and(|l| first < l) {
                    return false;
                }
                last = Some(end);
            }
        }
        true
    }

    /// A whole trajectory from one topic (`--topic`): for a Path, Odometry or PoseStamped
    /// the series `x`, `y`, `phi`; for a TwistStamped or Twist `vx_body`, `vy_body`, `omega`.
    /// All on the same times.
    ///
    /// A Path is one message holding the whole path, and a planner republishes it as it
    /// replans: only the topic's last Path (by log time) is read. Its rows are its poses, timed
    /// by the poses' own stamps whatever `stamp` says (the message's log time is one time for
    /// all); a Path whose stamps are all zero has times 0, 1, 2, … ns and
    /// [`Trajectory::timed`] false (geometry only, for `retime`).
    pub fn trajectory(&self, topic: &str, stamp: Stamp) -> Result<Trajectory> {
        match self.trajectory_wants(topic)? {
            None => self.path(topic),
            Some(wants) => Ok(Trajectory {
                series: self.series(&wants, stamp)?,
                timed: true,
            }),
        }
    }

    /// The series of a whole trajectory from `topic` (as [`Bag::trajectory`] reads it), as
    /// wants to read with others; None for a Path, whose poses are all in one message.
    pub fn trajectory_wants(&self, topic: &str) -> Result<Option<Vec<Want>>> {
        let kind = self.kind(topic)?;
        let names = match kind {
            Kind::Path => return Ok(None),
            Kind::Odometry | Kind::PoseStamped => ["x", "y", "phi"],
            Kind::TwistStamped | Kind::Twist => ["vx_body", "vy_body", "omega"],
            Kind::JointState | Kind::Imu => {
                return Err(BagError::on(
                    topic,
                    BagProblem::WrongType {
                        found: kind.name().into(),
                        expected: TRAJECTORY_TYPES.to_vec(),
                    },
                )
                .into());
            }
        };
        Ok(Some(names.iter().map(|n| Want::new(*n, topic)).collect()))
    }

    /// A joint's name alone (`--map pos_fl=front_left_wheel_joint`) as that joint of the
    /// bag's one JointState topic: when the signal is no topic (ROS topics start with `/`)
    /// and the bag has exactly one JointState topic.
    fn joint_shorthand(&self, want: &Want) -> Option<Want> {
        let slashed = format!("/{}", pick::split(&want.signal).0);
        let topics = || self.sources.iter().flat_map(|s| s.channels.values());
        if want.signal.starts_with('/') || topics().any(|c| c.topic == slashed) {
            // A topic written without its slash is refused as absent, listing the topics.
            return None;
        }
        let mut joint_topics = topics()
            .filter(|c| {
                c.schema.as_ref().and_then(|s| Kind::from_name(&s.0)) == Some(Kind::JointState)
            })
            .map(|c| c.topic.as_str());
        let topic = joint_topics.next()?;
        if joint_topics.any(|t| t != topic) {
            return None;
        }
        Some(Want::new(
            want.ours.clone(),
            format!("{topic}.{}", want.signal),
        ))
    }

    /// The poses of the last Path on `topic`.
    fn path(&self, topic: &str) -> Result<Trajectory> {
        // The latest message by log time, later in the file on a tie; its index in the topic.
        let mut last: Option<(u64, u64, Vec<u8>)> = None;
        let mut k = 0;
        for source in &self.sources {
            let wanted = source_channels(source, topic);
            source
                .messages(&wanted, |(), log, data| {
                    if last.as_ref().is_none_or(|(t, _, _)| log >= *t) {
                        last = Some((log, k, data.to_vec()));
                    }
                    k += 1;
                    Ok(())
                })
                .map_err(|e| source.locate(e))?;
        }
        let Some((_, k, data)) = last else {
            return Err(BagError::on(topic, BagProblem::NoMessage).into());
        };
        let at = |p: BagProblem| BagError::on(topic, p).at_message(k);
        let path: PathMsg = cdr::decode(&data).map_err(at)?;
        let timed = path.poses.iter().any(|p| p.header.stamp.ns() != 0);
        let mut times = Vec::with_capacity(path.poses.len());
        for (i, pose) in path.poses.iter().enumerate() {
            let t = if timed {
                pose.header.stamp.ns()
            } else {
                i as i64
            };
            if let Some(&previous) = times.last()
                && t <= previous
            {
                return Err(at(BagProblem::StampOrder { previous, stamp: t }).into());
            }
            times.push(t);
        }
        let column = |ours: &str, f: &dyn Fn(&messages::Pose) -> f64| Series {
            ours: ours.to_string(),
            signal: topic.to_string(),
            times: times.clone(),
            values: path.poses.iter().map(|p| f(&p.pose)).collect(),
            radians: ours == "phi",
        };
        Ok(Trajectory {
            series: vec![
                column("x", &|p| p.position.x),
                column("y", &|p| p.position.y),
                column("phi", &|p| p.orientation.yaw()),
            ],
            timed,
        })
    }

    /// The message type of `topic`, checked in every file that has it: a ROS 2 schema, CDR
    /// messages, a type that is read, the same in every file.
    fn kind(&self, topic: &str) -> Result<Kind> {
        let mut found: Option<Kind> = None;
        for source in &self.sources {
            for c in source.channels.values().filter(|c| c.topic == topic) {
                let kind = channel_kind(c, || self.bag_types()).map_err(|e| source.locate(e))?;
                if found.is_some_and(|f| f != kind) {
                    return Err(source
                        .locate(BagError::on(
                            topic,
                            BagProblem::WrongType {
                                found: kind.name().into(),
                                expected: vec![found.expect("checked").name()],
                            },
                        ))
                        .into());
                }
                found = Some(kind);
            }
        }
        found.ok_or_else(|| {
            let present = self
                .inventory()
                .map(|i| i.items.into_iter().map(|i| i.name).collect())
                .unwrap_or_default();
            BagError::on(topic, BagProblem::TopicAbsent { present }).into()
        })
    }

    /// The bag's message types, each once, in the order of its topics.
    fn bag_types(&self) -> Vec<String> {
        let mut types: Vec<String> = Vec::new();
        for item in self.inventory().map(|i| i.items).unwrap_or_default() {
            if !types.contains(&item.kind) {
                types.push(item.kind);
            }
        }
        types
    }
}

/// The types `--topic` reads.
const TRAJECTORY_TYPES: [&str; 5] = [
    "nav_msgs/msg/Path",
    "nav_msgs/msg/Odometry",
    "geometry_msgs/msg/PoseStamped",
    "geometry_msgs/msg/TwistStamped",
    "geometry_msgs/msg/Twist",
];

/// The channels of `source` on `topic`.
fn source_channels(source: &Source, topic: &str) -> BTreeMap<u16, ()> {
    source
        .channels
        .iter()
        .filter(|(_, c)| c.topic == topic)
        .map(|(id, _)| (*id, ()))
        .collect()
}

/// The kind of a channel's messages, with its schema and encodings checked.
fn channel_kind(
    c: &container::Channel,
    bag_types: impl FnOnce() -> Vec<String>,
) -> std::result::Result<Kind, BagError> {
    let on = |p| BagError::on(&c.topic, p);
    let Some((name, encoding)) = &c.schema else {
        return Err(on(BagProblem::NoSchema));
    };
    if !matches!(encoding.as_str(), "ros2msg" | "ros2idl") {
        return Err(on(BagProblem::Encoding {
            found: format!("schema encoding '{encoding}'"),
        }));
    }
    if c.message_encoding != "cdr" {
        return Err(on(BagProblem::Encoding {
            found: format!("message encoding '{}'", c.message_encoding),
        }));
    }
    Kind::from_name(name).ok_or_else(|| {
        on(BagProblem::UnknownType {
            found: name.clone(),
            bag_types: bag_types(),
        })
    })
}

/// Which topic and which of its numbers each want reads ([`Bag::plan`]).
struct Plan {
    /// The wanted topics, each once, with their picks.
    topics: Vec<Wanted>,
    /// Per want: its topic (an index into `topics`) and its pick there.
    slots: Vec<(usize, usize)>,
    /// Per want: its signal, a joint's shorthand written out.
    signals: Vec<String>,
}

/// A whole trajectory read from one topic.
#[derive(Debug, Clone, PartialEq)]
pub struct Trajectory {
    /// Its series, all on the same times.
    pub series: Vec<Series>,
    /// False for a Path without stamps: the poses are geometry only.
    pub timed: bool,
}
