//! One wanted topic as its messages are read: each message decoded once, the picked numbers
//! kept (nothing else), and at the end its times by the stamp asked for, in log-time order.

use super::cdr::{self, Flat};
use super::joints::Joints;
use super::messages::{self, Kind};
use super::pick::{Part, Pick};
use crate::error::{BagError, BagProblem, Result};
use crate::log::Stamp;

/// A log time (u64 ns) as our i64 ns; MCAP times beyond 2262 do not occur in a recording.
pub(super) fn ns(t: u64) -> i64 {
    i64::try_from(t).unwrap_or(i64::MAX)
}

/// One wanted topic: its picks and, as read, each message's times and the picked numbers.
#[derive(Debug)]
pub(super) struct Wanted {
    pub(super) topic: String,
    kind: Kind,
    picks: Vec<Pick>,
    /// Log time of each message, ns.
    log: Vec<i64>,
    /// Header stamp of each message, ns (empty for a Twist).
    header: Vec<i64>,
    /// One column per pick.
    pub(super) values: Vec<Vec<f64>>,
    /// The bag's indexes say this topic's messages come in log-time order
    /// ([`Wanted::claim_order`]): one that does not is then an error.
    claimed: bool,
    /// The first kept message logged before the one kept before it: its index in the topic,
    /// its log time and the previous one's (None: the log times came in order, and no sort
    /// is needed).
    disorder: Option<(u64, i64, i64)>,
    /// The first kept message's index and log time, and the last kept one's log time (kept
    /// when the times themselves are handed over: [`Wanted::take`]).
    first_kept: Option<(u64, i64)>,
    last_log: Option<i64>,
    /// A JointState's buffers, reused from message to message.
    joints: Joints,
    /// Each pick's joint index in the last JointState (found again when its names change).
    joint_index: Vec<usize>,
    /// Messages decoded, kept or not (a message's index in its topic).
    seen: u64,
    /// The first JointState that lacked a wanted joint: such messages are skipped (a
    /// `/joint_states` merged from several publishers names other joints in each), and it is
    /// the error when no message has them all.
    absent: Option<BagError>,
}

impl Wanted {
    pub(super) fn new(topic: &str, kind: Kind) -> Wanted {
        Wanted {
            topic: topic.to_string(),
            kind,
            picks: Vec::new(),
            log: Vec::new(),
            header: Vec::new(),
            values: Vec::new(),
            claimed: false,
            disorder: None,
            first_kept: None,
            last_log: None,
            joints: Joints::default(),
            joint_index: Vec::new(),
            seen: 0,
            absent: None,
        }
    }

    /// The same topic and picks, nothing read yet: for another thread to read a later run of
    /// the file into, then [`Wanted::append`]ed.
    pub(super) fn fresh(&self) -> Wanted {
        let mut w = Wanted::new(&self.topic, self.kind);
        w.claimed = self.claimed;
        for pick in &self.picks {
            w.add(pick.clone());
        }
        w
    }

    /// Appends what `later` read from the messages after ours (its message indices follow
    /// ours).
    pub(super) fn append(&mut self, later: Wanted) {
        let reordered = match (self.last_log, later.first_kept) {
            (Some(last), Some((k, first))) if first < last => Some((self.seen + k, first, last)),
            _ => None,
        };
        let later_disorder = later
            .disorder
            .map(|(k, logged, previous)| (self.seen + k, logged, previous));
        self.disorder = self.disorder.or(reordered).or(later_disorder);
        if self.first_kept.is_none() {
            self.first_kept = later.first_kept.map(|(k, t)| (self.seen + k, t));
        }
        self.last_log = later.last_log.or(self.last_log);
        if self.absent.is_none() {
            self.absent = later.absent.map(|e| self.later(e));
        }
        self.log.extend_from_slice(&later.log);
        self.header.extend_from_slice(&later.header);
        for (column, more) in self.values.iter_mut().zip(&later.values) {
            column.extend_from_slice(more);
        }
        self.seen += later.seen;
    }

    /// An error that a [`Wanted::fresh`] copy of this topic found, at the message it names
    /// counted from the start of the topic (ours come first).
    pub(super) fn later(&self, mut e: BagError) -> BagError {
        if e.topic.as_deref() == Some(self.topic.as_str())
            && let Some(k) = &mut e.message
        {
            *k += self.seen;
        }
        e
    }

    /// Pick `p` is a quaternion's yaw: radians by its type.
    pub(super) fn is_yaw(&self, p: usize) -> bool {
        matches!(self.picks[p], Pick::Yaw(_))
    }

    /// Adds a pick, and its column; returns its index.
    pub(super) fn add(&mut self, pick: Pick) -> usize {
        self.picks.push(pick);
        self.values.push(Vec::new());
        self.picks.len() - 1
    }

    /// Decodes one message and keeps its picked numbers.
    pub(super) fn push(
        &mut self,
        log: u64,
        data: &[u8],
        flat: &mut Flat,
    ) -> std::result::Result<(), BagError> {
        let k = self.seen;
        self.seen += 1;
        let at = |p: BagProblem| BagError::on(&self.topic, p).at_message(k);
        let log = ns(log);
        let stamp = if self.kind == Kind::JointState {
            self.joints.read(data).map_err(at)?;
            if !self.joints.same_names || self.joint_index.len() != self.picks.len() {
                let found = self
                    .picks
                    .iter()
                    .map(|p| joint_index(&self.joints, p))
                    .collect::<std::result::Result<_, _>>();
                match found {
                    Ok(index) => self.joint_index = index,
                    Err(problem) => {
                        self.joint_index.clear();
                        self.absent.get_or_insert_with(|| at(problem));
                        return Ok(());
                    }
                }
            }
            for ((pick, &i), column) in self
                .picks
                .iter()
                .zip(&self.joint_index)
                .zip(&mut self.values)
            {
                column.push(joint_value(&self.joints, pick, i).map_err(at)?);
            }
            Some(self.joints.stamp)
        } else {
            cdr::decode_flat(self.kind, data, flat).map_err(at)?;
            for (pick, column) in self.picks.iter().zip(&mut self.values) {
                column.push(match *pick {
                    Pick::Leaf(i) => flat.leaves[i],
                    Pick::Yaw(i) => {
                        let q = messages::Quaternion {
                            x: flat.leaves[i],
                            y: flat.leaves[i + 1],
                            z: flat.leaves[i + 2],
                            w: flat.leaves[i + 3],
                        };
                        let norm = q.x * q.x + q.y * q.y + q.z * q.z + q.w * q.w;
                        // NaN (no orientation) is not a length either.
                        if norm.is_nan() || norm <= 1e-12 {
                            return Err(at(BagProblem::NoOrientation));
                        }
                        q.yaw()
                    }
                    Pick::Joint { .. } => unreachable!("joints are picked from JointStates only"),
                });
            }
            flat.stamp
        };
        if let Some(previous) = self.last_log
            && log < previous
        {
            self.disorder.get_or_insert((k, log, previous));
        }
        self.first_kept.get_or_insert((k, log));
        self.last_log = Some(log);
        self.log.push(log);
        if let Some(s) = stamp {
            self.header.push(s);
        }
        Ok(())
    }

    /// The bag's indexes say this topic's messages come in log-time order.
    pub(super) fn claim_order(&mut self) {
        self.claimed = true;
    }

    /// Whether the bag's indexes say so ([`Wanted::claim_order`]).
    pub(super) fn claimed(&self) -> bool {
        self.claimed
    }

    /// The error of a message logged out of the order the bag's indexes claim, if one was.
    pub(super) fn index_lie(&self) -> Option<BagError> {
        let (k, logged, previous) = self.disorder.filter(|_| self.claimed)?;
        Some(BagError::on(&self.topic, BagProblem::IndexOrder { previous, logged }).at_message(k))
    }

    /// Whether the times by `stamp` are the header stamps (else the log times).
    pub(super) fn uses_header(&self, stamp: Stamp) -> bool {
        stamp == Stamp::Header && self.kind.has_header()
    }

    /// The message last [`Wanted::push`]ed, when it was kept (a JointState without the
    /// wanted joints is not): its time (the header stamp with `header`, else the log time),
    /// with its picked numbers in `numbers`. What was kept is then forgotten (rows made as the
    /// messages are read need each once); the messages' count goes on.
    pub(super) fn take(&mut self, header: bool, numbers: &mut [f64]) -> Option<i64> {
        let t = if header {
            self.header.last()
        } else {
            self.log.last()
        };
        let t = *t?;
        for (n, column) in numbers.iter_mut().zip(&mut self.values) {
            *n = column
                .pop()
                .expect("a number per pick of each message kept");
            column.clear();
        }
        self.log.clear();
        self.header.clear();
        Some(t)
    }

    /// The messages' times by `stamp`, in log-time order, and that order when it is not the
    /// file's (for the columns); header stamps checked to increase.
    pub(super) fn times(&self, stamp: Stamp) -> Result<(Vec<i64>, Option<Vec<usize>>)> {
        // Sorted only when a message came logged before the one before it.
        let order: Option<Vec<usize>> = self.disorder.is_some().then(|| {
            let mut order: Vec<usize> = (0..self.log.len()).collect();
            order.sort_by_key(|&i| self.log[i]);
            order
        });
        if self.log.is_empty()
            && let Some(absent) = &self.absent
        {
            return Err(absent.clone().into());
        }
        if let Some(lie) = self.index_lie() {
            return Err(lie.into());
        }
        let use_header = self.uses_header(stamp);
        let source = if use_header { &self.header } else { &self.log };
        let times: Vec<i64> = match &order {
            Some(order) => order.iter().map(|&i| source[i]).collect(),
            None => source.clone(),
        };
        if use_header && let Some(k) = times.windows(2).position(|w| w[1] <= w[0]) {
            return Err(BagError::on(
                &self.topic,
                BagProblem::StampOrder {
                    previous: times[k],
                    stamp: times[k + 1],
                },
            )
            // The message's index in the file's order, not in the sorted one.
            .at_message(order.as_ref().map_or(k + 1, |o| o[k + 1]) as u64)
            .into());
        }
        Ok((times, order))
    }
}

/// The index of a pick's joint in a JointState.
fn joint_index(m: &Joints, pick: &Pick) -> std::result::Result<usize, BagProblem> {
    let Pick::Joint { name, .. } = pick else {
        unreachable!("a JointState is read by joint");
    };
    m.index(name).ok_or_else(|| BagProblem::JointAbsent {
        joint: name.clone(),
        present: m.names().map(str::to_string).collect(),
    })
}

/// A joint's position, velocity or effort in one JointState: the joint at index `i`.
fn joint_value(m: &Joints, pick: &Pick, i: usize) -> std::result::Result<f64, BagProblem> {
    let Pick::Joint { name, part } = pick else {
        unreachable!("a JointState is read by joint");
    };
    let values = match part {
        Part::Position => &m.position,
        Part::Velocity => &m.velocity,
        Part::Effort => &m.effort,
    };
    values.get(i).copied().ok_or_else(|| {
        BagProblem::BadMessage(format!(
            "joint '{name}' has no {}: the message's {} array has {} values for {} joints",
            part.name(),
            part.name(),
            values.len(),
            m.len()
        ))
    })
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::log::bag::messages::{Header, PoseStamped, Time};

    /// PoseStampeds of x = k stamped `stamps` (s), logged at 10 + k s.
    fn wanted(stamps: &[i32]) -> Wanted {
        let mut w = Wanted::new("/pose", Kind::PoseStamped);
        w.add(Pick::Leaf(0));
        let (mut flat, mut bytes) = (Flat::default(), Vec::new());
        for (k, &sec) in stamps.iter().enumerate() {
            let mut m = PoseStamped {
                header: Header {
                    stamp: Time { sec, nanosec: 0 },
                    frame_id: "map".into(),
                },
                ..PoseStamped::default()
            };
            m.pose.position.x = k as f64;
            cdr::encode(&m, &mut bytes).unwrap();
            w.push((10 + k as u64) * 1_000_000_000, &bytes, &mut flat)
                .unwrap();
        }
        w
    }

    /// PoseStampeds logged at `logs` (s), pushed into `w`.
    fn logged(w: &mut Wanted, logs: &[u64]) {
        let (mut flat, mut bytes) = (Flat::default(), Vec::new());
        let m = PoseStamped::default();
        cdr::encode(&m, &mut bytes).unwrap();
        for &t in logs {
            w.push(t * 1_000_000_000, &bytes, &mut flat).unwrap();
        }
    }

    /// A message logged before the one before it, where the bag's indexes claim the topic
    /// is in log-time order, is the error at its index; read by one thread or by two (the
    /// second half appended, the misplaced message in it or at its start), the same error.
    #[test]
    fn a_message_out_of_the_claimed_order_is_located_by_one_thread_or_two() {
        let logs = [1, 2, 3, 5, 4, 6, 7];
        let said = |w: &Wanted| w.index_lie().map(|e| e.to_string());
        let mut one = Wanted::new("/pose", Kind::PoseStamped);
        one.add(Pick::Leaf(0));
        logged(&mut one, &logs);
        assert_eq!(said(&one), None, "not claimed: sorted, no error");
        one.claim_order();
        let e = said(&one).expect("claimed");
        assert!(
            e.contains("message 4") && e.contains("4000000000 ns"),
            "{e}"
        );
        for cut in 0..=logs.len() {
            let mut first = Wanted::new("/pose", Kind::PoseStamped);
            first.add(Pick::Leaf(0));
            first.claim_order();
            let mut second = first.fresh();
            logged(&mut first, &logs[..cut]);
            logged(&mut second, &logs[cut..]);
            first.append(second);
            assert_eq!(said(&first), Some(e.clone()), "cut at {cut}");
        }
    }

    #[test]
    fn a_stamp_before_the_previous_is_located() {
        let w = wanted(&[1, 3, 2, 4]);
        let e = match w.times(Stamp::Header).unwrap_err() {
            crate::Error::Bag(e) => *e,
            other => panic!("{other}"),
        };
        assert_eq!((e.topic.as_deref(), e.message), (Some("/pose"), Some(2)));
        assert!(e.to_string().contains("is before the previous"), "{e}");
        let (times, order) = w.times(Stamp::Log).unwrap();
        assert_eq!(times, [10, 11, 12, 13].map(|s| s * 1_000_000_000));
        assert_eq!(order, None);
        assert_eq!(w.values[0], [0.0, 1.0, 2.0, 3.0]);
    }

    #[test]
    fn messages_logged_out_of_order_come_sorted_with_their_numbers() {
        let mut w = wanted(&[1, 2]);
        let mut flat = Flat::default();
        let mut bytes = Vec::new();
        let m = PoseStamped {
            header: Header {
                stamp: Time { sec: 0, nanosec: 5 },
                frame_id: String::new(),
            },
            ..PoseStamped::default()
        };
        cdr::encode(&m, &mut bytes).unwrap();
        // Logged before both.
        w.push(3, &bytes, &mut flat).unwrap();
        let (times, order) = w.times(Stamp::Header).unwrap();
        assert_eq!(times, [5, 1_000_000_000, 2_000_000_000]);
        assert_eq!(order, Some(vec![2, 0, 1]));
    }

    /// Joints found by name again when a message names others: the same joint from
    /// reordered names; a message without it is skipped (merged publishers), and refused at
    /// that message only when no message has it.
    #[test]
    fn joints_are_found_again_when_the_names_change() {
        use crate::log::bag::messages::JointState;
        use crate::log::bag::pick::Part;
        let mut w = Wanted::new("/js", Kind::JointState);
        w.add(Pick::Joint {
            name: "b".into(),
            part: Part::Velocity,
        });
        let mut flat = Flat::default();
        let mut bytes = Vec::new();
        let names = [vec!["a", "b"], vec!["a", "b"], vec!["b", "a"], vec!["a"]];
        for (k, names) in names.iter().enumerate() {
            let m = JointState {
                header: Header {
                    stamp: Time {
                        sec: k as i32,
                        nanosec: 0,
                    },
                    frame_id: String::new(),
                },
                name: names.iter().map(|n| n.to_string()).collect(),
                velocity: names
                    .iter()
                    .map(|n| if *n == "b" { 10.0 + k as f64 } else { -1.0 })
                    .collect(),
                ..JointState::default()
            };
            cdr::encode(&m, &mut bytes).unwrap();
            w.push(k as u64, &bytes, &mut flat).unwrap();
        }
        assert_eq!(w.values[0], [10.0, 11.0, 12.0]);
        assert_eq!(w.times(Stamp::Log).unwrap().0, [0, 1, 2]);
        // A topic none of whose messages has the joint: the first one's error.
        let mut none = Wanted::new("/js", Kind::JointState);
        none.add(Pick::Joint {
            name: "c".into(),
            part: Part::Velocity,
        });
        for k in 0..2 {
            none.push(k, &bytes, &mut flat).unwrap();
        }
        let e = none.times(Stamp::Log).unwrap_err().to_string();
        assert!(e.contains("message 0") && e.contains("'c'"), "{e}");
    }
}
