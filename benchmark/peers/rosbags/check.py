"""footmark's ROS bags against rosbags' (see run.sh). Prints one JSON object."""

import json
import subprocess
import sys
import tempfile
from pathlib import Path

import numpy as np
import scipy.io
from rosbags.rosbag1 import Writer as Writer1
from rosbags.rosbag2 import Reader, StoragePlugin, Writer
from rosbags.typesys import Stores, get_typestore

ORIGIN = 1_700_000_000
TOPIC = "/foot/imu"
FRAME = "foot_link"


def load(trial):
    m = scipy.io.loadmat(trial)
    imu = np.asarray(m["imu"], dtype=float)
    ts = np.asarray(m["ts"], dtype=float).ravel()
    return ts, imu


def stamps(ts):
    """Whole seconds and nanoseconds of each time, from ORIGIN (to the nearest ns)."""
    out = []
    for t in ts:
        ns = int(round(float(t) * 1e9))
        out.append((ORIGIN + ns // 1_000_000_000, ns % 1_000_000_000))
    return out


def imu_msg(store, sec, nsec, row):
    T = store.types
    return T["sensor_msgs/msg/Imu"](
        header=T["std_msgs/msg/Header"](
            stamp=T["builtin_interfaces/msg/Time"](sec=sec, nanosec=nsec), frame_id=FRAME
        ),
        orientation=T["geometry_msgs/msg/Quaternion"](x=0.0, y=0.0, z=0.0, w=1.0),
        orientation_covariance=np.array([-1.0] + [0.0] * 8),
        angular_velocity=T["geometry_msgs/msg/Vector3"](x=row[3], y=row[4], z=row[5]),
        angular_velocity_covariance=np.zeros(9),
        linear_acceleration=T["geometry_msgs/msg/Vector3"](x=row[0], y=row[1], z=row[2]),
        linear_acceleration_covariance=np.zeros(9),
    )


def write_ros2(path, plugin, ts, imu):
    store = get_typestore(Stores.ROS2_HUMBLE)
    with Writer(path, version=8, storage_plugin=plugin) as w:
        c = w.add_connection(TOPIC, "sensor_msgs/msg/Imu", typestore=store)
        for (sec, nsec), row in zip(stamps(ts), imu):
            msg = imu_msg(store, sec, nsec, row)
            w.write(c, sec * 1_000_000_000 + nsec, store.serialize_cdr(msg, "sensor_msgs/msg/Imu"))


def write_ros1(path, ts, imu):
    store = get_typestore(Stores.ROS1_NOETIC)
    T = store.types
    with Writer1(path) as w:
        c = w.add_connection(TOPIC, "sensor_msgs/msg/Imu", typestore=store)
        for (sec, nsec), row in zip(stamps(ts), imu):
            msg = T["sensor_msgs/msg/Imu"](
                header=T["std_msgs/msg/Header"](
                    seq=0, stamp=T["builtin_interfaces/msg/Time"](sec=sec, nanosec=nsec), frame_id=FRAME
                ),
                orientation=T["geometry_msgs/msg/Quaternion"](x=0.0, y=0.0, z=0.0, w=1.0),
                orientation_covariance=np.array([-1.0] + [0.0] * 8),
                angular_velocity=T["geometry_msgs/msg/Vector3"](x=row[3], y=row[4], z=row[5]),
                angular_velocity_covariance=np.zeros(9),
                linear_acceleration=T["geometry_msgs/msg/Vector3"](x=row[0], y=row[1], z=row[2]),
                linear_acceleration_covariance=np.zeros(9),
            )
            w.write(c, sec * 1_000_000_000 + nsec, store.serialize_ros1(msg, "sensor_msgs/msg/Imu"))


def write_csv(path, ts, imu):
    """The samples with the times footmark gives the stamps: whole seconds since the
    first stamp's second, plus the nanoseconds (the same IEEE operations)."""
    st = stamps(ts)
    sec0 = st[0][0]
    with open(path, "w") as f:
        f.write("t,ax,ay,az,gx,gy,gz\n")
        for (sec, nsec), row in zip(st, imu):
            t = float(sec - sec0) + float(nsec) * 1e-9
            f.write(",".join(repr(float(x)) for x in [t, *row]) + "\n")


def footmark(exe, *args):
    r = subprocess.run([exe, *map(str, args)], capture_output=True, text=True)
    return r.returncode, r.stdout, r.stderr.strip()


def main():
    trial, exe = sys.argv[1], sys.argv[2]
    ts, imu = load(trial)
    out = {"trial": Path(trial).name, "samples": len(ts), "rosbags": __import__("importlib.metadata").metadata.version("rosbags")}
    ins = ["--detector", "shoe", "--gamma", "1e7", "--json"]
    with tempfile.TemporaryDirectory() as d:
        d = Path(d)
        write_csv(d / "trial.csv", ts, imu)
        code, _, err = footmark(exe, "ins", d / "trial.csv", *ins, "--out", d / "csv.csv")
        assert code == 0, err
        want = (d / "csv.csv").read_bytes()
        # ROS 2, MCAP storage: footmark reads the storage file itself
        write_ros2(d / "mcap_bag", StoragePlugin.MCAP, ts, imu)
        mcap_file = next((d / "mcap_bag").glob("*.mcap"))
        code, info, err = footmark(exe, "info", mcap_file, "--json")
        assert code == 0, err
        info = json.loads(info)
        code, res, err = footmark(exe, "ins", mcap_file, *ins, "--out", d / "mcap.csv")
        assert code == 0, err
        out["ros2_mcap"] = {
            "ins_mode": json.loads(res)["mode"],
            "info_topic": info["bag"]["topic"],
            "info_frame_id": info["bag"]["frame_id"],
            "info_samples": info["samples"],
            "trajectory_bytes_equal_to_csv_run": (d / "mcap.csv").read_bytes() == want,
        }
        # ROS 2, SQLite storage (the bag folder) and a ROS 1 bag
        write_ros2(d / "sqlite_bag", StoragePlugin.SQLITE3, ts, imu)
        write_ros1(d / "trial.bag", ts, imu)
        for key, p in [("ros2_sqlite_folder", d / "sqlite_bag"), ("ros1", d / "trial.bag")]:
            code, info, err = footmark(exe, "info", p, "--json")
            assert code == 0, err
            info = json.loads(info)
            code, res, err = footmark(exe, "ins", p, *ins, "--out", d / f"{key}.csv")
            assert code == 0, err
            out[key] = {
                "ins_mode": json.loads(res)["mode"],
                "info_layout": info["layout"],
                "info_topic": info["bag"]["topic"],
                "info_type": info["bag"]["topics"][0]["type"],
                "info_samples": info["samples"],
                "trajectory_bytes_equal_to_csv_run": (d / f"{key}.csv").read_bytes() == want,
            }
        # footmark's trajectory bag read back by rosbags
        code, _, err = footmark(exe, "ins", d / "trial.csv", *ins, "--out", d / "traj.mcap")
        assert code == 0, err
        rows = [list(map(float, l.split(","))) for l in want.decode().splitlines()[1:]]
        store = get_typestore(Stores.ROS2_HUMBLE)
        with Reader(d / "traj.mcap") as r:
            conns = [(c.topic, c.msgtype) for c in r.connections]
            n, same_p, same_q, max_dt, frames = 0, 0, 0, 0.0, set()
            for c, t_log, raw in r.messages():
                m = store.deserialize_cdr(raw, c.msgtype)
                row = rows[n]
                t = m.header.stamp.sec + m.header.stamp.nanosec * 1e-9
                max_dt = max(max_dt, abs(t - row[0]))
                p, q = m.pose.position, m.pose.orientation
                same_p += [p.x, p.y, p.z] == row[1:4]
                same_q += [q.w, q.x, q.y, q.z] == row[7:11]
                frames.add(m.header.frame_id)
                n += 1
        out["trajectory_bag_read_by_rosbags"] = {
            "connections": conns,
            "messages": n,
            "csv_rows": len(rows),
            "frames": sorted(frames),
            "positions_bit_equal": same_p,
            "orientations_bit_equal": same_q,
            "max_stamp_minus_csv_time_s": max_dt,
        }
        # the trajectory bag of a bag input, read by rosbags: stamped on the input's clock
        # (its seconds since 1970), each pose's stamp its IMU sample's to 1 ns
        code, res, err = footmark(exe, "ins", mcap_file, *ins, "--out", d / "bag_traj.mcap")
        assert code == 0, err
        res = json.loads(res)
        want_ns = [sec * 1_000_000_000 + nsec for sec, nsec in stamps(ts)]
        with Reader(d / "bag_traj.mcap") as r:
            got_ns = [
                (lambda m: m.header.stamp.sec * 1_000_000_000 + m.header.stamp.nanosec)(
                    store.deserialize_cdr(raw, c.msgtype)
                )
                for c, t_log, raw in r.messages()
            ]
        out["trajectory_bag_of_a_bag_input"] = {
            "mode": res["mode"],
            "time_origin_s": res.get("time_origin_s"),
            "messages": len(got_ns),
            "max_abs_stamp_minus_input_stamp_ns": max(
                abs(g - w) for g, w in zip(got_ns, want_ns)
            ),
        }
    print(json.dumps(out, indent=1))


if __name__ == "__main__":
    main()
