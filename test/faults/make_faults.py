#!/usr/bin/python3
"""The field-fault corpus (docs/reliability.md), made from one clean simulated flight.

Each case is a directory CASE/ with the inputs of one `seageo process` run (ins.csv,
pod.csv, detections.csv, truth.csv, flight.lcmlog or flight.bag, whichever the case
needs) — the faults that real logs bring: out-of-range INS rows, a byte-order mark,
separators and quotes a spreadsheet writes, binary tails of a power cut, flipped
bytes and cut files, streams recorded under other names. The expectations are in
test_field_faults.sh beside this file.

Usage: make_faults.py CLEAN_DIR OUT_DIR
"""
import os
import shutil
import struct
import sys

SYNC = 0xEDA1DA01


def read(path):
    with open(path, "rb") as f:
        return f.read()


def write(path, data):
    os.makedirs(os.path.dirname(path), exist_ok=True)
    with open(path, "wb") as f:
        f.write(data if isinstance(data, bytes) else data.encode())


def lines(path):
    return read(path).decode().splitlines(keepends=True)


def case(out, name, clean, keep=("ins.csv", "pod.csv", "detections.csv", "truth.csv")):
    d = os.path.join(out, name)
    os.makedirs(d, exist_ok=True)
    for f in keep:
        shutil.copy(os.path.join(clean, f), d)
    return d


def replace_field(path, row, column, value):
    """Sets field `column` of data row `row` (1 = first after the header)."""
    rows = lines(path)
    fields = rows[row].rstrip("\n").split(",")
    fields[column] = value
    rows[row] = ",".join(fields) + "\n"
    write(path, "".join(rows))


# --- LCM logs -------------------------------------------------------------------------

def lcm_events(data):
    events, pos = [], 0
    while pos + 28 <= len(data):
        sync, number, stamp, clen, dlen = struct.unpack(">IqqII", data[pos:pos + 28])
        channel = data[pos + 28:pos + 28 + clen]
        payload = data[pos + 28 + clen:pos + 28 + clen + dlen]
        events.append([pos, number, stamp, channel, payload])
        pos += 28 + clen + dlen
    return events


def lcm_log(events):
    out = bytearray()
    for _, number, stamp, channel, payload in events:
        out += struct.pack(">IqqII", SYNC, number, stamp, len(channel), len(payload)) + channel + payload
    return bytes(out)


# --- bags ------------------------------------------------------------------------------

sys.path.insert(0, os.path.join(os.path.dirname(os.path.abspath(__file__)), "..", "tools"))
from bag_edit import copy_bag as edit_bag, header_length  # noqa: E402


def copy_bag(src, dst, change):
    """Copies a bag message by message; change(topic, raw bytes) → (topic, bytes)."""
    edit_bag(src, dst, lambda topic, data, stamp: change(topic, data) + (stamp,))


def main(clean, out):
    ins_rows = len(lines(os.path.join(clean, "ins.csv"))) - 1
    mid = ins_rows // 2

    # 1. Out-of-range INS/pod rows: each must be refused, with its reason, and keep
    # the images around it from being interpolated through it.
    for name, column, value in (("ins_lat_91", 1, "91.0"), ("ins_lon_400", 2, "400.0"), ("ins_pitch_95", 5, "95.0")):
        d = case(out, name, clean)
        replace_field(os.path.join(d, "ins.csv"), mid, column, value)
    d = case(out, "pod_focal_zero", clean)
    replace_field(os.path.join(d, "pod.csv"), mid, 3, "0")

    # 2. Text that is not quite our CSV.
    d = case(out, "truth_bom", clean)
    write(os.path.join(d, "truth.csv"), b"\xef\xbb\xbf" + read(os.path.join(d, "truth.csv")))
    d = case(out, "truth_no_stamp", clean)
    rows = lines(os.path.join(d, "truth.csv"))
    header = rows[0].rstrip("\n").split(",")
    keep = [i for i, h in enumerate(header) if h != "stamp"]
    write(os.path.join(d, "truth.csv"),
          "".join(",".join(r.rstrip("\n").split(",")[i] for i in keep) + "\n" for r in rows))
    for name, convert in (("ins_semicolons", lambda t: t.replace(",", ";")),
                          ("ins_tabs", lambda t: t.replace(",", "\t")),
                          ("ins_upper_case", lambda t: t.split("\n", 1)[0].upper() + "\n" + t.split("\n", 1)[1])):
        d = case(out, name, clean)
        write(os.path.join(d, "ins.csv"), convert(read(os.path.join(d, "ins.csv")).decode()))
    d = case(out, "detections_quoted", clean)  # a quote opened and never closed
    rows = lines(os.path.join(d, "detections.csv"))
    fields = rows[len(rows) // 3].rstrip("\n").split(",")
    fields[3] = '"' + fields[3]
    rows[len(rows) // 3] = ",".join(fields) + "\n"
    write(os.path.join(d, "detections.csv"), "".join(rows))
    # A detector's export as pandas or a spreadsheet writes it: every field quoted, and a
    # label column with commas and quotes in it (the reader ignores the column).
    d = case(out, "detections_label_quoted", clean)
    rows = lines(os.path.join(d, "detections.csv"))
    labels = ['boat, small', 'say "raft"', '', 'debris']
    quoted = ['"' + '","'.join(rows[0].rstrip("\n").split(",") + ["label"]) + '"\n']
    for i, r in enumerate(rows[1:]):
        label = labels[i % len(labels)].replace('"', '""')
        quoted.append('"' + '","'.join(r.rstrip("\n").split(",")) + '","' + label + '"\n')
    write(os.path.join(d, "detections.csv"), "".join(quoted))
    d = case(out, "detections_binary_tail", clean)  # a power cut: the last block is garbage
    data = read(os.path.join(d, "detections.csv"))
    cut = data[: int(len(data) * 0.9)]
    tail = bytes((i * 37 + 11) % 256 for i in range(6000)) + b"\x00" * 3000 + b"\n1682906410.0,\x00\x00,1,320,256\n"
    write(os.path.join(d, "detections.csv"), cut + tail)

    # 3. The wrong stream name: our own launch files' topics, lower-case channels.
    d = case(out, "bag_namespaced", clean, keep=("truth.csv",))
    copy_bag(os.path.join(clean, "flight.bag"), os.path.join(d, "flight.bag"), lambda t, b: ("/seageo" + t, b))
    d = case(out, "lcm_lower_case", clean, keep=("truth.csv",))
    events = lcm_events(read(os.path.join(clean, "flight.lcmlog")))
    for e in events:
        e[3] = e[3].lower()
    write(os.path.join(d, "flight.lcmlog"), lcm_log(events))

    # 4. One bad byte in an LCM log; a length of 0x7fffffff; a cut last event.
    log = bytearray(read(os.path.join(clean, "flight.lcmlog")))
    offsets = [e[0] for e in lcm_events(bytes(log))]
    d = case(out, "lcm_flipped_sync", clean, keep=("truth.csv",))
    flipped = bytearray(log)
    flipped[offsets[len(offsets) // 10]] ^= 0x20
    write(os.path.join(d, "flight.lcmlog"), bytes(flipped))
    d = case(out, "lcm_huge_length", clean, keep=("truth.csv",))
    huge = bytearray(log)
    at = offsets[len(offsets) // 2]
    huge[at + 24:at + 28] = struct.pack(">I", 0x7FFFFFFF)
    write(os.path.join(d, "flight.lcmlog"), bytes(huge))
    d = case(out, "lcm_cut", clean, keep=("truth.csv",))
    write(os.path.join(d, "flight.lcmlog"), bytes(log[: offsets[-3] + 40]))
    d = case(out, "lcm_ins_lat_91", clean, keep=("truth.csv",))
    events = lcm_events(bytes(log))
    ins_events = [e for e in events if e[3] == b"INS"]
    target = ins_events[len(ins_events) // 2]
    target[4] = target[4][:16] + struct.pack(">d", 91.0) + target[4][24:]  # fingerprint, utime, lat
    write(os.path.join(d, "flight.lcmlog"), lcm_log(events))

    # 5. Bags: a DetectionArray that claims 10^9 detections, an INS row at latitude 91,
    # a bag cut short (no index).
    d = case(out, "bag_huge_array", clean, keep=("truth.csv",))
    state = {"n": 0}

    def huge_array(topic, data):
        if topic != "/detections":
            return topic, data
        state["n"] += 1
        if state["n"] != 100:
            return topic, data
        at = header_length(data) + 8  # after the header and int64 frame: uint32 count
        return topic, data[:at] + struct.pack("<I", 1000000000) + data[at + 4:]
    copy_bag(os.path.join(clean, "flight.bag"), os.path.join(d, "flight.bag"), huge_array)
    d = case(out, "bag_ins_lat_91", clean, keep=("truth.csv",))
    state["n"] = 0

    def ins_lat_91(topic, data):
        if topic != "/ins":
            return topic, data
        state["n"] += 1
        if state["n"] != 500:
            return topic, data
        at = header_length(data)
        return topic, data[:at] + struct.pack("<d", 91.0) + data[at + 8:]
    copy_bag(os.path.join(clean, "flight.bag"), os.path.join(d, "flight.bag"), ins_lat_91)
    d = case(out, "bag_cut", clean, keep=("truth.csv",))
    bag = read(os.path.join(clean, "flight.bag"))
    write(os.path.join(d, "flight.bag"), bag[: int(len(bag) * 0.97)])
    return 0


if __name__ == "__main__":
    sys.exit(main(sys.argv[1], sys.argv[2]))
