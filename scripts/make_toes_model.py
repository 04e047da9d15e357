"""Derive the bundled toes model from the bundled Moco 2D model (treadgait_ros/data/moco2d_toes/).

    .venv/bin/python scripts/make_toes_model.py [OUT_DIR]    (default: treadgait_ros/data/moco2d_toes)

From data/moco2d/2D_gait.osim: each WeldJoint mtp_<side> becomes a PinJoint with one coordinate
mtp_angle_<side> (range -30 .. 60 deg, its frames and axis the weld's), and each foot gets a third
contact sphere toe_<side> on toes_<side>, a copy of the front sphere (radius, stiffness,
dissipation, friction) 4.5 cm ahead of the mtp joint, and a SpringGeneralizedForce
mtp_spring_<side> on mtp_angle_<side> (MTP_STIFFNESS, MTP_VISCOSITY). From
data/moco2d/referenceCoordinates.sto: the same table with the mtp angles at 0 (the reference
walked with welded toes). test/test_toes_model.py checks that the bundled files are what this
script writes.
"""
from __future__ import annotations

import copy
import sys
import xml.etree.ElementTree as ET
from pathlib import Path

DATA = Path(__file__).resolve().parents[1] / "treadgait_ros" / "data"
SOURCE_MODEL = DATA / "moco2d" / "2D_gait.osim"
SOURCE_REFERENCE = DATA / "moco2d" / "referenceCoordinates.sto"
MTP_RANGE_RAD = "-0.52359878 1.04719755"   # -30 .. 60 deg (dorsiflexion of the toes positive)
TOE_SPHERE_X_M = 0.045                      # along the toes body, from the mtp joint
# the passive moment of the metatarsophalangeal joint, linear: Sasaki et al. 2009 as OpenSim toe
# models set it (SpringGeneralizedForce, rest angle 0)
MTP_STIFFNESS = "25"    # N m/rad
MTP_VISCOSITY = "0.03"  # N m s/rad
SIDES = "rl"


def _spring(side: str) -> ET.Element:
    spring = ET.Element("SpringGeneralizedForce", name=f"mtp_spring_{side}")
    for tag, text in (("coordinate", f"mtp_angle_{side}"), ("stiffness", MTP_STIFFNESS),
                      ("rest_length", "0"), ("viscosity", MTP_VISCOSITY)):
        ET.SubElement(spring, tag).text = text
    return spring


def _toes_model(source: Path) -> ET.ElementTree:
    tree = ET.parse(source, ET.XMLParser(target=ET.TreeBuilder(insert_comments=True)))
    model = tree.getroot().find("Model")
    joints = model.find("JointSet/objects")
    for side in SIDES:
        weld = joints.find(f"WeldJoint[@name='mtp_{side}']")
        weld.tag = "PinJoint"
        coordinates = ET.Element("coordinates")
        coordinate = ET.SubElement(coordinates, "Coordinate", name=f"mtp_angle_{side}")
        ET.SubElement(coordinate, "default_value").text = "0"
        ET.SubElement(coordinate, "range").text = MTP_RANGE_RAD
        ET.SubElement(coordinate, "clamped").text = "false"
        weld.insert(2, coordinates)
    geometries = model.find("ContactGeometrySet/objects")
    forces = model.find("components")
    for side in SIDES:
        front = geometries.find(f"ContactSphere[@name='front_{side}']")
        toe = copy.deepcopy(front)
        toe.set("name", f"toe_{side}")
        toe.find("socket_frame").text = f"/bodyset/toes_{side}"
        z = front.find("location").text.split()[2]
        toe.find("location").text = f"{TOE_SPHERE_X_M} {_toe_sphere_y(model, side, front)!r} {z}"
        geometries.insert(list(geometries).index(front) + 1, toe)
        contact = forces.find(f"SmoothSphereHalfSpaceForce[@name='contactFront_{side}']")
        toe_contact = copy.deepcopy(contact)
        toe_contact.set("name", f"contactToe_{side}")
        toe_contact.find("socket_sphere").text = f"/contactgeometryset/toe_{side}"
        forces.insert(list(forces).index(contact) + 1, toe_contact)
        forces.insert(list(forces).index(toe_contact) + 1, _spring(side))
    ET.indent(tree, space="\t")
    return tree


def _toe_sphere_y(model: ET.Element, side: str, front: ET.Element) -> float:
    """Height of the toe sphere's centre in the toes frame (m): the front sphere's, so that both
    touch a level floor together with the toes straight."""
    joint = model.find(f"JointSet/objects/PinJoint[@name='mtp_{side}']")
    parent = [f for f in joint.find("frames") if f.find("socket_parent").text.endswith(f"calcn_{side}")][0]
    mtp_y = float(parent.find("translation").text.split()[1])
    return round(float(front.find("location").text.split()[1]) - mtp_y, 10)


def _toes_reference(source: Path) -> str:
    """The reference table with mtp_angle_r and mtp_angle_l columns of zeros."""
    lines = source.read_text().splitlines()
    end = next(i for i, line in enumerate(lines) if line.strip() == "endheader")
    header = [("nColumns=" + str(int(line.split("=")[1]) + 2)) if line.startswith("nColumns=") else line
              for line in lines[:end + 1]]
    labels = lines[end + 1].split("\t") + [f"/jointset/mtp_{side}/mtp_angle_{side}/value" for side in SIDES]
    rows = [line.split("\t") + ["0", "0"] for line in lines[end + 2:] if line.strip()]
    return "\n".join(header + ["\t".join(labels)] + ["\t".join(r) for r in rows]) + "\n"


def write(out_dir: Path) -> None:
    """The toes model and its reference into out_dir (created if needed)."""
    out_dir.mkdir(parents=True, exist_ok=True)
    _toes_model(SOURCE_MODEL).write(out_dir / "2D_gait_toes.osim", xml_declaration=True, encoding="UTF-8")
    (out_dir / "referenceCoordinates.sto").write_text(_toes_reference(SOURCE_REFERENCE))


if __name__ == "__main__":
    write(Path(sys.argv[1]) if len(sys.argv) > 1 else DATA / "moco2d_toes")
