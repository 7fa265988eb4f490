#!/usr/bin/python3
"""The window layout of rviz/seageo.rviz, as rviz stores it: the hex of Qt's
QMainWindow::saveState() ("QMainWindow State" under "Window Geometry"), which is the only
place a dock's size can be given. Written here from a readable description so that the
layout can be changed without a display: the overlay camera docked on the right at its
native 640 × 512 px (one image pixel a screen pixel, so that its labels read at the size
the overlay draws them), the Displays panel on the left (hidden by default: the map and
the camera are what a crew watches; rviz's left-edge button shows it), Views hidden.

The format (Qt 5's QMainWindowLayoutState::saveState, read back by restoreState; every
integer big-endian, 32 bits unless said, strings as QDataStream writes QString: byte
length, then UTF-16BE):
  0x000000ff version marker, 0 (our version)
  0xfd (8 bits) dock areas: their count, then each: area (0 left, 1 right, 2 top,
       3 bottom), its width and height, and its layout:
         0xfc (8 bits) a sequence; orientation (8 bits: 1 horizontal, 2 vertical); items;
         each item 0xfb (8 bits), the dock's object name (rviz: the panel's or display's
         name), flags (8 bits: 1 visible, 2 floating), then docked: position and size along
         the sequence, minimum and maximum size (0x00ffffff: none)
       the central widget's width and height; the four corners' areas (1 left, 2 right,
       4 top, 8 bottom)
  0xfc (8 bits) tool bars: lines; each: area, count; each bar: name, visible (8 bits),
       position, size (-1: its own), and two words of floating geometry (0 docked)
Usage: window_state.py            prints the hex
       window_state.py --check RVIZ   exit 1 unless RVIZ's "QMainWindow State" is it (a test)"""
import re
import struct
import sys

OVERLAY = "Camera overlay"  # the Image display's Name in seageo.rviz
WINDOW_W, WINDOW_H = 1600, 900
OVERLAY_W, OVERLAY_H = 640, 512
TITLE_H = 23  # a dock's title bar
AREA_H = WINDOW_H - 80  # below the menu and tool bars
NO_LIMIT = 0x00FFFFFF


def u8(v):
    return struct.pack(">B", v)


def i32(v):
    return struct.pack(">i", v)


def name(s):
    data = s.encode("utf-16-be")
    return i32(len(data)) + data


def docked(dock, visible, pos, size, minimum=0, maximum=NO_LIMIT):
    return b"\xfb" + name(dock) + u8(1 if visible else 0) + i32(pos) + i32(size) + i32(minimum) + i32(maximum)


def sequence(orientation, items):
    return b"\xfc" + u8(orientation) + i32(len(items)) + b"".join(items)


def state():
    left_w, right_w = 260, OVERLAY_W + 8
    vertical = 2
    areas = [
        (0, left_w, AREA_H, sequence(vertical, [docked("Displays", False, 0, AREA_H, 100)])),
        (1, right_w, AREA_H, sequence(vertical, [
            docked(OVERLAY, True, 0, OVERLAY_H + TITLE_H, OVERLAY_H + TITLE_H),
            docked("Views", False, OVERLAY_H + TITLE_H + 4, AREA_H - OVERLAY_H - TITLE_H - 4, 100)])),
    ]
    out = i32(0xFF) + i32(0) + b"\xfd" + i32(len(areas))
    for area, w, h, layout in areas:
        out += i32(area) + i32(w) + i32(h) + layout
    out += i32(WINDOW_W - right_w) + i32(AREA_H)  # the central widget (the 3D view), left dock hidden
    out += i32(4) + i32(4) + i32(8) + i32(8)  # top corners to the top area, bottom ones to the bottom
    out += b"\xfc" + i32(1) + i32(2) + i32(1) + name("Tools") + u8(1) + i32(0) + i32(-1) + i32(0) + i32(0)
    return out.hex()


if __name__ == "__main__":
    if len(sys.argv) == 3 and sys.argv[1] == "--check":
        found = re.search(r"^\s*QMainWindow State: ([0-9a-f]+)\s*$", open(sys.argv[2]).read(), re.M)
        if not found or found.group(1) != state():
            sys.exit(f"{sys.argv[2]}: its QMainWindow State is not what rviz/window_state.py writes (run it and paste)")
        print(f"{sys.argv[2]}: window state as rviz/window_state.py writes it")
    else:
        sys.stdout.write(state() + "\n")
