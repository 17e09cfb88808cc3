"""ROS 2 bags of a 3-wheel omni base written by real writers, for the bag reader's tests
(issue 23). Run by hand, never by CI:

    /work/peers/.venv-bag/bin/python scripts/bag_fixture.py
    /work/peers/.venv-bag/bin/python scripts/bag_fixture.py --check FILE.mcap...

Writers (PyPI): `mcap` + `mcap-ros2-support` (Foxglove's MCAP writer and its ROS 2 CDR
encoder) for the single files, `rosbags` (its rosbag2 Writer, storage plugin mcap) for the
rosbag2 folder; the message definitions are rosbags' own (`Typestore.generate_msgdef`, the
text rosbag2 records). The versions in use are written into the sidecar CSV's header.

The robot is robots/ros_omni3.yaml: three omni wheels on a ring of R = 0.18 m, wheel i (named
1, 2, 3 as omnidrive numbers them) at θ_i = wheel_offset + (i−1)·120° counter-clockwise from
+x, radius r = 0.05 m, rolling clockwise along the ring, so r·ω_i = sin θ_i·vx − cos θ_i·vy −
R·ω (the robot file's convention, ros2_controllers' omni_wheel_drive_controller). The joints
are named wheel_1_joint, wheel_2_joint, wheel_3_joint.

The motion: 4 s of a smooth body twist (vx, vy, ω each a sum of sines under a sin² envelope,
so it starts and ends at rest), integrated finely (RK4 at 0.1 ms) for the pose and the wheel
angles. Header stamps are the sample times from T0 = 1 700 000 000 s; log times lag them by
1.5 ms plus a deterministic jitter under 1 ms, so header stamps and log times differ.

Written under tests/data/bags/:
- omni3.mcap (zstd chunks of 16 KiB, so several): /joint_states (JointState, 100 Hz, position
  and velocity), /imu/data (Imu, 200 Hz, times offset by 2.5 ms, orientation from the yaw,
  angular_velocity.z = ω), /odom (Odometry, 50 Hz, frame odom, child base_link, body twist),
  /cmd_vel (Twist, 50 Hz), /plan (nav_msgs/Path twice: a stale plan at 0.2 s, then the plan
  at 0.5 s: 41 poses of the true path every 0.1 s, stamps zero), /chatter (std_msgs/String,
  a type the reader does not decode).
- omni3_lz4.mcap: the same messages in lz4 chunks.
- omni3/ (rosbag2 folder: metadata.yaml, omni3.mcap) by rosbags' Writer: the same messages,
  in zstd chunks (its storage compression).
- odd.mcap: the bad inputs a real writer can make: /odom with a header stamp repeated at its
  message 3, /odom_json (message encoding json), /short (an Odometry of 20 bytes), /twist_be
  (a Twist encoded big endian: vx 1.25, vy −0.5, ω 0.75, logged at 1 s).
- omni3_truth.csv: every number written, by topic: `topic,header_ns,log_ns,v0..v5` with
  joint_states v = pos_1..3, omega_1..3; imu v = yaw, omega; odom v = x, y, phi, vx, vy, ω;
  cmd_vel v = vx, vy, ω; plan v = x, y, phi (one row per pose of the last plan). Floats by
  repr() (they round-trip exactly).

`--check` reads bags with mcap-ros2-support's decoder and prints what it finds (used once, by
hand, on bags written by omnidrive's writer).
"""
import math
import os
import shutil
import struct
import sys
from importlib.metadata import version

from mcap.writer import CompressionType
from mcap.writer import Writer as RawWriter
from mcap_ros2.writer import Writer as Ros2Writer
from rosbags.rosbag2 import CompressionFormat, CompressionMode, StoragePlugin
from rosbags.rosbag2 import Writer as Rosbag2Writer
from rosbags.typesys import Stores, get_typestore

ROOT = os.path.dirname(os.path.dirname(os.path.abspath(__file__)))
OUT = os.path.join(ROOT, "tests", "data", "bags")
T0 = 1_700_000_000 * 10**9
DURATION = 4.0
R, r, OFFSET = 0.18, 0.05, 0.0
THETAS = [OFFSET + i * 2 * math.pi / 3 for i in range(3)]
JOINTS = [f"wheel_{i + 1}_joint" for i in range(3)]
STORE = get_typestore(Stores.ROS2_HUMBLE)


def robot_matches():
    """The constants above are those of robots/ros_omni3.yaml."""
    text = open(os.path.join(ROOT, "robots", "ros_omni3.yaml")).read()
    want = {"wheel_count": "3", "robot_radius": "0.18", "wheel_offset": "0.0", "radius": "0.05"}
    for line in text.splitlines():
        key, _, rest = line.partition(":")
        if key.strip() in want:
            assert rest.split("#")[0].strip() == want[key.strip()], line


def twist(t):
    """The body twist (vx, vy, ω) at t s: zero at 0 and DURATION with zero slope."""
    env = math.sin(math.pi * t / DURATION) ** 2
    vx = 0.6 * math.sin(2 * math.pi * t / DURATION) + 0.3
    vy = 0.4 * math.sin(math.pi * t / DURATION + 0.5) - 0.1
    w = 0.9 * math.cos(2 * math.pi * t / DURATION)
    return (env * vx, env * vy, env * w)


def wheel_speeds(vx, vy, w):
    return [(math.sin(th) * vx - math.cos(th) * vy - R * w) / r for th in THETAS]


def derivative(state, t):
    """d/dt of (x, y, phi, a1, a2, a3)."""
    vx, vy, w = twist(t)
    phi = state[2]
    c, s = math.cos(phi), math.sin(phi)
    return [c * vx - s * vy, s * vx + c * vy, w] + wheel_speeds(vx, vy, w)


def motion():
    """The state every 0.1 ms (index k ↔ k·1e-4 s), by RK4."""
    h = 1e-4
    n = round(DURATION / h)
    state = [0.0] * 6
    states = [state]
    for k in range(n):
        t = k * h
        k1 = derivative(state, t)
        k2 = derivative([a + h / 2 * b for a, b in zip(state, k1)], t + h / 2)
        k3 = derivative([a + h / 2 * b for a, b in zip(state, k2)], t + h / 2)
        k4 = derivative([a + h * b for a, b in zip(state, k3)], t + h)
        state = [a + h / 6 * (b + 2 * c + 2 * d + e) for a, b, c, d, e in zip(state, k1, k2, k3, k4)]
        states.append(state)
    return states


def wrap(a):
    return math.atan2(math.sin(a), math.cos(a))


def jitter(k):
    """A deterministic lag of the log time behind the stamp, 1.5 to 2.5 ms."""
    return 1_500_000 + (k * 7919) % 1_000_000


def stamp(ns):
    return {"sec": ns // 10**9, "nanosec": ns % 10**9}


def quat(yaw):
    return {"x": 0.0, "y": 0.0, "z": math.sin(yaw / 2), "w": math.cos(yaw / 2)}


def zero_vec():
    return {"x": 0.0, "y": 0.0, "z": 0.0}


def messages(states):
    """(topic, type, log_ns, message dict, truth row or None) in log-time order."""
    out = []

    def at(t_ns):
        k = round(t_ns / 1e5)  # ns → 0.1 ms index
        assert k * 100_000 == t_ns, t_ns
        return states[k]

    def add(topic, kind, period_ns, offset_ns, make):
        k = 0
        while offset_ns + k * period_ns <= DURATION * 1e9 + 0.5:
            t = offset_ns + k * period_ns
            msg, truth = make(t, at(t))
            out.append((topic, kind, T0 + t + jitter(k), msg, (T0 + t, truth)))
            k += 1

    def joints(t, s):
        om = wheel_speeds(*twist(t / 1e9))
        msg = {"header": {"stamp": stamp(T0 + t), "frame_id": ""}, "name": JOINTS,
               "position": s[3:6], "velocity": om, "effort": []}
        return msg, s[3:6] + om

    def imu(t, s):
        w = twist(t / 1e9)[2]
        yaw = wrap(s[2])
        msg = {"header": {"stamp": stamp(T0 + t), "frame_id": "imu_link"}, "orientation": quat(yaw),
               "orientation_covariance": [0.0] * 9,
               "angular_velocity": {"x": 0.0, "y": 0.0, "z": w}, "angular_velocity_covariance": [0.0] * 9,
               "linear_acceleration": zero_vec(), "linear_acceleration_covariance": [0.0] * 9}
        return msg, [yaw, w]

    def odom(t, s):
        vx, vy, w = twist(t / 1e9)
        yaw = wrap(s[2])
        msg = {"header": {"stamp": stamp(T0 + t), "frame_id": "odom"}, "child_frame_id": "base_link",
               "pose": {"pose": {"position": {"x": s[0], "y": s[1], "z": 0.0}, "orientation": quat(yaw)},
                        "covariance": [0.0] * 36},
               "twist": {"twist": {"linear": {"x": vx, "y": vy, "z": 0.0}, "angular": {"x": 0.0, "y": 0.0, "z": w}},
                         "covariance": [0.0] * 36}}
        return msg, [s[0], s[1], yaw, vx, vy, w]

    def cmd(t, s):
        vx, vy, w = twist(t / 1e9)
        return {"linear": {"x": vx, "y": vy, "z": 0.0}, "angular": {"x": 0.0, "y": 0.0, "z": w}}, [vx, vy, w]

    add("/joint_states", "sensor_msgs/msg/JointState", 10_000_000, 0, joints)
    add("/imu/data", "sensor_msgs/msg/Imu", 5_000_000, 2_500_000, imu)
    add("/odom", "nav_msgs/msg/Odometry", 20_000_000, 0, odom)
    add("/cmd_vel", "geometry_msgs/msg/Twist", 20_000_000, 0, cmd)
    for k, (t, last) in enumerate([(200_000_000, 11), (500_000_000, 41)]):
        poses, truth = [], []
        for i in range(last):
            s = states[i * 1000]  # every 0.1 s
            yaw = wrap(s[2]) if k else 0.0
            x, y = (s[0], s[1]) if k else (0.1 * i, 0.0)
            poses.append({"header": {"stamp": stamp(0), "frame_id": "odom"},
                          "pose": {"position": {"x": x, "y": y, "z": 0.0}, "orientation": quat(yaw)}})
            truth.append([x, y, yaw])
        msg = {"header": {"stamp": stamp(T0 + t), "frame_id": "odom"}, "poses": poses}
        out.append(("/plan", "nav_msgs/msg/Path", T0 + t + jitter(k), msg, (T0 + t, truth if k else None)))
    out.append(("/chatter", "std_msgs/msg/String", T0 + 1_000_000_000, {"data": "hello"}, (T0, None)))
    out.sort(key=lambda m: m[2])
    return out


def write_mcap(path, msgs, compression):
    with open(path, "wb") as f:
        w = Ros2Writer(f, chunk_size=16 * 1024, compression=compression)
        schemas = {}
        for topic, kind, log, msg, _ in msgs:
            if kind not in schemas:
                schemas[kind] = w.register_msgdef(kind, STORE.generate_msgdef(kind, ros_version=2)[0])
            w.write_message(topic, schemas[kind], msg, log_time=log, publish_time=log)
        w.finish()


def rosbags_message(kind, value):
    """The rosbags dataclass of `kind` holding `value` (nested dicts)."""
    import numpy as np

    cls = STORE.types[kind]
    args = {}
    for fname, fdef in STORE.fielddefs[kind][1]:
        v = value[fname]
        node, detail = fdef
        if node == 2:  # NAME: a message type
            args[fname] = rosbags_message(detail, v)
        elif node in (3, 4):  # ARRAY, SEQUENCE
            elem = detail[0]
            if elem[0] == 2:
                args[fname] = [rosbags_message(elem[1], e) for e in v]
            elif elem[1][0] == "string":
                args[fname] = list(v)
            else:
                args[fname] = np.array(v, dtype=np.float64)
        else:
            args[fname] = v
    return cls(**args)


def write_folder(path, msgs):
    if os.path.exists(path):
        shutil.rmtree(path)
    w = Rosbag2Writer(path, version=9, storage_plugin=StoragePlugin.MCAP)
    # zstd chunks, as `ros2 bag record --storage-preset-profile zstd_fast` writes them.
    w.set_compression(CompressionMode.STORAGE, CompressionFormat.ZSTD)
    with w:
        conns = {}
        for topic, kind, log, msg, _ in msgs:
            if topic not in conns:
                conns[topic] = w.add_connection(topic, kind, typestore=STORE)
            w.write(conns[topic], log, STORE.serialize_cdr(rosbags_message(kind, msg), kind))


def write_odd(path):
    """Bad inputs made by a real writer (Foxglove's `mcap`), the CDR by mcap-ros2-support's
    encoder or by hand."""
    from mcap_ros2._dynamic import serialize_dynamic

    odom_def = STORE.generate_msgdef("nav_msgs/msg/Odometry", ros_version=2)[0]
    twist_def = STORE.generate_msgdef("geometry_msgs/msg/Twist", ros_version=2)[0]
    encode = serialize_dynamic("nav_msgs/msg/Odometry", odom_def)["nav_msgs/msg/Odometry"]
    with open(path, "wb") as f:
        w = RawWriter(f, chunk_size=4096, compression=CompressionType.NONE)
        w.start(profile="ros2", library="bag_fixture.py")
        odom = w.register_schema("nav_msgs/msg/Odometry", "ros2msg", odom_def.encode())
        twist_s = w.register_schema("geometry_msgs/msg/Twist", "ros2msg", twist_def.encode())
        json_s = w.register_schema("nav_msgs/msg/Odometry", "jsonschema", b"{}")
        c_odom = w.register_channel("/odom", "cdr", odom)
        c_json = w.register_channel("/odom_json", "json", json_s)
        c_short = w.register_channel("/short", "cdr", odom)
        c_be = w.register_channel("/twist_be", "cdr", twist_s)
        for k in range(6):
            t = T0 + [0, 1, 2, 2, 4, 5][k] * 10_000_000  # message 3 repeats message 2's stamp
            msg = {"header": {"stamp": stamp(t), "frame_id": "odom"}, "child_frame_id": "base_link",
                   "pose": {"pose": {"position": {"x": float(k), "y": 0.0, "z": 0.0}, "orientation": quat(0.0)},
                            "covariance": [0.0] * 36},
                   "twist": {"twist": {"linear": zero_vec(), "angular": zero_vec()}, "covariance": [0.0] * 36}}
            log = T0 + k * 10_000_000 + 1_000_000
            w.add_message(c_odom, log_time=log, publish_time=log, sequence=k, data=encode(msg))
        w.add_message(c_json, log_time=T0, publish_time=T0, data=b'{"pose": 1}')
        w.add_message(c_short, log_time=T0, publish_time=T0, data=bytes([0, 1, 0, 0]) + bytes(16))
        be = bytes([0, 0, 0, 0]) + struct.pack(">6d", 1.25, -0.5, 0.0, 0.0, 0.0, 0.75)
        w.add_message(c_be, log_time=10**9, publish_time=10**9, data=be)
        w.finish()


def write_truth(path, msgs):
    with open(path, "w") as f:
        f.write(f"# bag_fixture.py: mcap {version('mcap')}, mcap-ros2-support {version('mcap-ros2-support')}, "
                f"rosbags {version('rosbags')}; robot ros_omni3 (R {R}, r {r}, wheel_offset {OFFSET})\n")
        f.write("topic,header_ns,log_ns,v0,v1,v2,v3,v4,v5\n")
        for topic, _, log, _, (header, truth) in msgs:
            if truth is None:
                continue
            rows = truth if topic == "/plan" else [truth]
            for row in rows:
                cells = [repr(float(v)) for v in row] + [""] * (6 - len(row))
                f.write(",".join([topic, str(header), str(log)] + cells) + "\n")


def check(paths):
    """Reads bags with mcap-ros2-support's decoder: the topics, counts and first messages."""
    from mcap.reader import make_reader
    from mcap_ros2.decoder import DecoderFactory

    for path in paths:
        with open(path, "rb") as f:
            reader = make_reader(f, decoder_factories=[DecoderFactory()])
            counts, first = {}, {}
            for schema, channel, message, decoded in reader.iter_decoded_messages():
                counts[channel.topic] = counts.get(channel.topic, 0) + 1
                first.setdefault(channel.topic, (schema.name, message.log_time, decoded))
            print(path, reader.get_header().profile, reader.get_header().library)
            for topic, n in counts.items():
                print(f"  {topic}: {n} messages; first: {first[topic]}")


def main():
    if sys.argv[1:2] == ["--check"]:
        check(sys.argv[2:])
        return
    robot_matches()
    os.makedirs(OUT, exist_ok=True)
    states = motion()
    msgs = messages(states)
    # The wheel speeds give the body twist back through the ring's pseudo-inverse: the
    # kinematics written are the ones odometry inverts.
    for t in (0.7, 1.9, 3.3):
        om = wheel_speeds(*twist(t))
        vx = sum(math.sin(th) * w for th, w in zip(THETAS, om)) * 2 * r / 3
        vy = -sum(math.cos(th) * w for th, w in zip(THETAS, om)) * 2 * r / 3
        w = -sum(om) * r / (3 * R)
        assert max(abs(a - b) for a, b in zip((vx, vy, w), twist(t))) < 1e-12
    write_mcap(os.path.join(OUT, "omni3.mcap"), msgs, CompressionType.ZSTD)
    write_mcap(os.path.join(OUT, "omni3_lz4.mcap"), msgs, CompressionType.LZ4)
    write_folder(os.path.join(OUT, "omni3"), msgs)
    write_odd(os.path.join(OUT, "odd.mcap"))
    write_truth(os.path.join(OUT, "omni3_truth.csv"), msgs)
    check([os.path.join(OUT, "omni3.mcap")])


if __name__ == "__main__":
    main()
