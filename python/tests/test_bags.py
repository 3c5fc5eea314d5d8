"""swarmex's rosbag2 recordings against an independent reader and writer, the `rosbags` package: rosbags
reads what `swarmex bag` writes (schemas, CDR), and `swarmex replay` and `swarmex score` read what
rosbags writes, in both storages (MCAP and SQLite), to the same results."""

import json
import sqlite3

import pytest

rosbags = pytest.importorskip("rosbags", reason="the rosbags package (pip install rosbags)")
from rosbags.highlevel import AnyReader  # noqa: E402
from rosbags.rosbag2 import StoragePlugin, Writer  # noqa: E402
from rosbags.typesys import Stores, get_typestore  # noqa: E402


@pytest.fixture(scope="module")
def written(cli, tmp_path_factory):
    """A run of three Tang-Jarvis robots on the maze, as swarmex writes it."""
    folder = tmp_path_factory.mktemp("bags")
    bag = folder / "run.mcap"
    code, out, err = cli("bag", "--env", "maze", "--set", "robots=3", "--out", str(bag))
    assert code == 0, err
    return folder, bag


def copies(folder, bag):
    """The bag read by rosbags and written again by rosbags, as MCAP and as SQLite."""
    with AnyReader([bag], default_typestore=get_typestore(Stores.ROS2_HUMBLE)) as reader:
        store = reader.typestore
        topics = {c.topic: (c.msgtype, c.msgcount) for c in reader.connections}
        messages = [
            (c.topic, c.msgtype, t, reader.deserialize(raw, c.msgtype)) for c, t, raw in reader.messages()
        ]
    out = {}
    for plugin, name in [(StoragePlugin.MCAP, "rosbags-mcap"), (StoragePlugin.SQLITE3, "rosbags-sqlite")]:
        path = folder / name
        with Writer(path, version=8, storage_plugin=plugin) as w:
            connections = {}
            for topic, msgtype, t, msg in messages:
                if topic not in connections:
                    connections[topic] = w.add_connection(topic, msgtype, typestore=store)
                w.write(connections[topic], t, store.serialize_cdr(msg, msgtype))
        out[name] = path
    return topics, messages, out


def test_rosbags_reads_what_swarmex_writes(written, tmp_path):
    _, bag = written
    topics, messages, _ = copies(tmp_path, bag)
    assert topics["/map"][0] == "nav_msgs/msg/OccupancyGrid"
    assert topics["/map_updates"][0] == "map_msgs/msg/OccupancyGridUpdate"
    assert topics["/tf"][0] == "tf2_msgs/msg/TFMessage"
    assert topics["/robot1/odom"][0] == "nav_msgs/msg/Odometry"
    first_map = next(m for topic, _, _, m in messages if topic == "/map")
    assert (first_map.info.width, first_map.info.height) == (50, 50)
    assert abs(first_map.info.resolution - 0.05) < 1e-6
    tf = next(m for topic, _, _, m in messages if topic == "/tf")
    assert [t.child_frame_id for t in tf.transforms] == [f"robot{i}/base_link" for i in (1, 2, 3)]


def test_replay_and_score_read_what_rosbags_writes_in_both_storages(cli, written, root, tmp_path):
    _, bag = written
    _, _, rewritten = copies(tmp_path, bag)
    assert any(p.suffix == ".db3" for p in rewritten["rosbags-sqlite"].iterdir())
    with sqlite3.connect(next(rewritten["rosbags-sqlite"].glob("*.db3"))) as db:
        assert db.execute("SELECT COUNT(*) FROM messages").fetchone()[0] > 100
    code, original, err = cli("replay", str(bag), "--strategy", "tang-jarvis,minpos", "--json")
    assert code == 0, err
    moments = json.loads(original)["moments"]
    assert len(moments) > 100
    truth = str(root / "maps" / "paper" / "maze.txt")
    code, score, err = cli("score", str(bag), "--truth", truth, "--json")
    assert code == 0, err
    for path in rewritten.values():
        code, out, err = cli("replay", str(path), "--strategy", "tang-jarvis,minpos", "--json")
        assert code == 0, err
        assert out == original
        code, out, err = cli("score", str(path), "--truth", truth, "--json")
        assert code == 0, err
        assert out == score


def test_an_unknown_encoding_and_a_bag_without_the_map_are_named(cli, written):
    folder, bag = written
    typestore = get_typestore(Stores.ROS2_HUMBLE)
    path = folder / "no-map"
    with Writer(path, version=8, storage_plugin=StoragePlugin.SQLITE3) as w:
        c = w.add_connection("/chatter", "std_msgs/msg/String", typestore=typestore)
        msg = typestore.types["std_msgs/msg/String"](data="hello")
        w.write(c, 1, typestore.serialize_cdr(msg, "std_msgs/msg/String"))
    code, _, err = cli("replay", str(path))
    assert code == 2
    assert "no nav_msgs/msg/OccupancyGrid on /map" in err
    assert "/chatter (std_msgs/msg/String, 1 messages)" in err
    # A map topic of another type.
    path = folder / "wrong-type"
    with Writer(path, version=8, storage_plugin=StoragePlugin.MCAP) as w:
        c = w.add_connection("/map", "std_msgs/msg/String", typestore=typestore)
        w.write(c, 1, typestore.serialize_cdr(msg, "std_msgs/msg/String"))
    code, _, err = cli("diagnose", str(path))
    assert code == 2
    assert "type std_msgs/msg/String, expected nav_msgs/msg/OccupancyGrid" in err
