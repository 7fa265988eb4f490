#!/usr/bin/python3
"""Checks a `seageo process` run's results.geojson and results.kml against the GIS
conventions they promise: RFC 7946 (closed rings of at least four positions, exterior
rings counter-clockwise, positions in range, ISO-8601 UTC times), each estimate
written once, thinning said in names, KML altitude modes that match the heights
written (only the platform track carries heights, as `absolute`, i.e. above mean sea
level), styled truth. Prints every problem; exit 1 if any.
Usage: check_gis.py results.geojson results.kml"""
import json
import re
import sys
import xml.etree.ElementTree as ET

ISO_UTC = re.compile(r"^\d{4}-\d\d-\d\dT\d\d:\d\d:\d\d(\.\d+)?Z$")
KML = "{http://www.opengis.net/kml/2.2}"
GX = "{http://www.google.com/kml/ext/2.2}"
problems = []


def twice_area(ring):
    """Shoelace in (lon, lat): positive for a counter-clockwise ring."""
    return sum(a[0] * b[1] - b[0] * a[1] for a, b in zip(ring, ring[1:]))


def check_ring(ring, where, exterior=True):
    if len(ring) < 4:
        problems.append(f"{where}: ring of {len(ring)} positions (RFC 7946 wants ≥ 4)")
        return
    if ring[0] != ring[-1]:
        problems.append(f"{where}: ring not closed")
    area = twice_area(ring)
    if exterior and not area > 0:
        problems.append(f"{where}: exterior ring clockwise (shoelace {area:.3g})")
    if not exterior and not area < 0:
        problems.append(f"{where}: hole counter-clockwise")


def check_position(p, where):
    if not (2 <= len(p) <= 3 and -180 <= p[0] <= 180 and -90 <= p[1] <= 90):
        problems.append(f"{where}: position {p} out of range")


def check_geojson(path):
    d = json.load(open(path))
    if d.get("type") != "FeatureCollection":
        problems.append(f"{path}: not a FeatureCollection")
    individual, thinned = set(), set()
    for i, f in enumerate(d["features"]):
        g, props = f["geometry"], f["properties"]
        where = f"{path} feature {i} ({props.get('kind')})"
        c = g["coordinates"]
        positions = [c] if g["type"] == "Point" else [p for ring in c for p in ring] if g["type"] == "Polygon" else c
        for p in positions:
            check_position(p, where)
        if g["type"] == "Polygon":
            for k, ring in enumerate(g["coordinates"]):
                check_ring(ring, where, exterior=k == 0)
        for key in ("time", "start_time", "end_time"):
            if key in props and not ISO_UTC.match(props[key]):
                problems.append(f"{where}: {key} {props[key]!r} is not ISO-8601 UTC")
        for t in props.get("coordTimes", []):
            if not ISO_UTC.match(t):
                problems.append(f"{where}: coordTimes entry {t!r} is not ISO-8601 UTC")
        if props.get("kind") == "estimate":
            individual.add(props["target_id"])
            if "time" not in props:
                problems.append(f"{where}: an estimate without its time")
        if props.get("kind") == "estimates":
            thinned.add(props["target_id"])
            if not re.search(r"\((every \d+\w\w|all \d+) of \d+\)|\(all \d+\)", props.get("name", "")):
                problems.append(f"{where}: thinned estimates whose name does not say the thinning")
        if props.get("kind") in ("truth", "truth_track") and not ({"marker-color", "stroke"} & props.keys()):
            problems.append(f"{where}: truth without a style")
    for target in individual & thinned:
        problems.append(f"{path}: target {target}'s estimates written twice (points and multi-point)")


def check_kml(path):
    root = ET.parse(path).getroot()
    for i, placemark in enumerate(root.iter(KML + "Placemark")):
        name = placemark.findtext(KML + "name", default="")
        where = f"{path} placemark {i} ({name!r})"
        modes = [m.text for m in placemark.iter(KML + "altitudeMode")]
        for coordinates in placemark.iter(KML + "coordinates"):
            tuples = [c.split(",") for c in coordinates.text.split()]
            with_height = any(len(t) == 3 for t in tuples)
            if with_height and "absolute" not in modes:
                problems.append(f"{where}: heights written without an altitude mode that uses them")
            if "absolute" in modes and not with_height:
                problems.append(f"{where}: absolute altitude mode without heights")
        if "absolute" in modes and "mean sea level" not in name:
            problems.append(f"{where}: absolute (above mean sea level) heights not said to be MSL")
        for ring in placemark.iter(KML + "LinearRing"):
            points = [tuple(float(v) for v in c.split(",")[:2]) for c in ring.findtext(KML + "coordinates").split()]
            check_ring(points, where)
        for when in list(placemark.iter(KML + "when")) + list(placemark.iter(KML + "begin")) + \
                list(placemark.iter(KML + "end")):
            if not ISO_UTC.match(when.text):
                problems.append(f"{where}: time {when.text!r} is not ISO-8601 UTC")
        if name.startswith("truth") and placemark.findtext(KML + "styleUrl") is None:
            problems.append(f"{where}: truth without a style")
        if name.startswith("estimates (") and not re.match(r"estimates \((every \d+\w\w|all \d+) of \d+\)|estimates \(all \d+\)", name):
            problems.append(f"{where}: thinned estimates whose name does not say the thinning")


check_geojson(sys.argv[1])
check_kml(sys.argv[2])
for p in problems[:40]:
    print(p)
if problems:
    print(f"{len(problems)} problems")
sys.exit(1 if problems else 0)
