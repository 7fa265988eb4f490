"""Bags edited message by message with Debian's python3-rosbag, the messages kept as
raw bytes (no generated Python messages needed). Shared by the test generators."""
import struct


def copy_bag(src, dst, change):
    """Copies a bag; change(topic, data, stamp) → (topic, data, stamp) or None to drop
    the message. stamp is the rospy.Time the message was recorded at (playback order)."""
    import rosbag
    with rosbag.Bag(src) as bag_in, rosbag.Bag(dst, "w") as bag_out:
        for topic, (datatype, data, md5, pos, pytype), stamp in bag_in.read_messages(raw=True):
            changed = change(topic, data, stamp)
            if changed is None:
                continue
            topic, data, stamp = changed
            bag_out.write(topic, (datatype, data, md5, pos, pytype), stamp, raw=True)


def header_length(data):
    """Bytes of a serialized std_msgs/Header: seq, stamp, frame_id (uint32 + text)."""
    return 12 + 4 + struct.unpack("<I", data[12:16])[0]


def header_stamp(data):
    """The header stamp of a serialized message, in seconds."""
    sec, nsec = struct.unpack("<II", data[4:12])
    return sec + nsec * 1e-9
