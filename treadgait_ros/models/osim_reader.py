"""Read an OpenSim .osim file (format 40000 and later) into a `spec.ModelSpec`.

Only what planar gait models use is read (see models/__init__.py for the list); any other
element or property raises ModelError naming it, so that nothing is skipped silently.
Visual-only elements (geometry, appearance) are ignored.  Planar models only: every
frame rotation must be about z and gravity must lie in the x-y plane.
"""
from __future__ import annotations

import math
import xml.etree.ElementTree as ET
from pathlib import Path

from treadgait_ros.errors import ModelError
from treadgait_ros.models.spec import (
    GROUND,
    BodySpec,
    CoordinateActuatorSpec,
    CoordinateSpec,
    CoordinateSpringSpec,
    FunctionSpec,
    HalfSpaceSpec,
    JointSpec,
    ModelSpec,
    MuscleSpec,
    Offset,
    PathPointSpec,
    SmoothContactSpec,
    SphereSpec,
)

DEFAULT_GRAVITY = (0.0, -9.80665, 0.0)
# Properties that only affect display; ignored wherever they appear.
VISUAL = {"FrameGeometry", "attached_geometry", "Appearance", "force_visualization_radius",
          "force_visualization_scale_factor", "display_preference", "color"}
# Model-level properties that carry no mechanics.
METADATA = {"credits", "publications", "assembly_accuracy", "defaults"}
JOINT_KINDS = {"PlanarJoint": "planar", "PinJoint": "pin", "WeldJoint": "weld"}
JOINT_COORDINATE_KINDS = {"planar": ("rotational", "translational", "translational"),
                          "pin": ("rotational",), "weld": ()}
UNSUPPORTED_SETS = {
    "ControllerSet": "controllers are not supported (controls are optimization variables)",
    "ConstraintSet": "kinematic constraints are not supported",
    "MarkerSet": "markers are not read by this reader",
    "ProbeSet": "probes are not supported",
    "ComponentSet": "generic components are not supported",
}
PLANAR_TOL = 1e-12


def read_osim(path: str | Path) -> ModelSpec:
    """Parse the .osim file at `path`; raises ModelError for a missing, malformed or
    unsupported file."""
    path = Path(path)
    if not path.is_file():
        raise ModelError(f"model file not found: {path}")
    try:
        root = ET.parse(path).getroot()
    except ET.ParseError as err:
        raise ModelError(f"model file {path} is not valid XML: {err}") from err
    model = root if root.tag == "Model" else root.find("Model")
    if model is None:
        raise ModelError(f"model file {path} has no <Model> element")
    return _Reader(model, str(path)).read()


def _floats(elem: ET.Element | None, n: int | None, where: str) -> tuple[float, ...]:
    if elem is None or elem.text is None:
        raise ModelError(f"{where}: missing value")
    try:
        values = tuple(float(v) for v in elem.text.split())
    except ValueError as err:
        raise ModelError(f"{where}: not a number list: {elem.text.strip()!r}") from err
    if n is not None and len(values) != n:
        raise ModelError(f"{where}: expected {n} numbers, got {elem.text.strip()!r}")
    return values


def _bool(elem: ET.Element, where: str) -> bool:
    text = (elem.text or "").strip().lower()
    if text not in ("true", "false"):
        raise ModelError(f"{where}: expected true or false, got {text!r}")
    return text == "true"


def _is_empty(elem: ET.Element) -> bool:
    """True for an element without child objects (e.g. an empty set or list)."""
    objects = elem.find("objects")
    children = list(objects) if objects is not None else [c for c in elem if c.tag != "groups"]
    return not children and not (elem.text or "").strip()


def _last(path_text: str | None) -> str:
    return (path_text or "").strip().rstrip("/").split("/")[-1]


class _Props:
    """The child properties of one element, checked against what the reader knows."""

    def __init__(self, elem: ET.Element, known: set[str], must_be_empty: set[str] = frozenset()):
        self.elem = elem
        self.where = f"{elem.tag} '{elem.get('name', '')}'"
        self.children: dict[str, ET.Element] = {}
        for child in elem:
            if child.tag in VISUAL:
                continue
            if child.tag in must_be_empty:
                if not _is_empty(child):
                    raise ModelError(f"{self.where}: <{child.tag}> with content is not supported")
                continue
            if child.tag not in known:
                raise ModelError(f"{self.where}: unsupported element <{child.tag}> "
                                 f"(the reader does not know it and will not ignore it)")
            self.children[child.tag] = child

    def get(self, tag: str) -> ET.Element | None:
        return self.children.get(tag)

    def floats(self, tag: str, n: int | None = None, default=None) -> tuple[float, ...]:
        if tag not in self.children and default is not None:
            return tuple(default)
        return _floats(self.children.get(tag), n, f"{self.where} <{tag}>")

    def float(self, tag: str, default: float | None = None) -> float:
        if tag not in self.children:
            if default is None:
                raise ModelError(f"{self.where}: missing <{tag}>")
            return default
        return self.floats(tag, 1)[0]

    def bool(self, tag: str, default: bool) -> bool:
        return _bool(self.children[tag], f"{self.where} <{tag}>") if tag in self.children else default

    def text(self, tag: str) -> str:
        elem = self.children.get(tag)
        if elem is None or not (elem.text or "").strip():
            raise ModelError(f"{self.where}: missing <{tag}>")
        return elem.text.strip()

    def require_false(self, tag: str, why: str) -> None:
        if self.bool(tag, False):
            raise ModelError(f"{self.where}: <{tag}> true is not supported ({why})")

    def require_true(self, tag: str, default: bool, why: str) -> None:
        if not self.bool(tag, default):
            raise ModelError(f"{self.where}: <{tag}> false is not supported ({why})")


def _planar_angle(orientation: tuple[float, ...], where: str) -> float:
    if abs(orientation[0]) > PLANAR_TOL or abs(orientation[1]) > PLANAR_TOL:
        raise ModelError(f"{where}: orientation {orientation} rotates out of the x-y plane "
                         f"(planar models only)")
    return orientation[2]


def _compose(outer: Offset, inner: Offset) -> Offset:
    """inner (expressed in outer's frame) expressed in outer's parent frame."""
    c, s = math.cos(outer.angle_z), math.sin(outer.angle_z)
    x, y, z = inner.translation
    ox, oy, oz = outer.translation
    return Offset(outer.frame, (ox + c * x - s * y, oy + s * x + c * y, oz + z),
                  outer.angle_z + inner.angle_z)


class _Reader:
    def __init__(self, model: ET.Element, source: str):
        self.model = model
        self.source = source
        self.bodies: list[BodySpec] = []
        self.joint_elems: list[ET.Element] = []
        self.offset_frames: dict[tuple[str, str], tuple[str, Offset]] = {}
        self.coordinates: dict[str, CoordinateSpec] = {}
        self.geometry: dict[str, ET.Element] = {}
        self.forces: list[ET.Element] = []

    # --- top level -------------------------------------------------------------------
    def read(self) -> ModelSpec:
        gravity = DEFAULT_GRAVITY
        handlers = {
            "BodySet": self._body_set, "JointSet": self._joint_set,
            "ForceSet": self._force_list, "components": self._force_list,
            "ContactGeometrySet": self._geometry_set,
        }
        for child in self.model:
            tag = child.tag
            if tag in METADATA or tag in VISUAL:
                continue
            if tag in ("Ground", "ground"):
                _Props(child, set(), must_be_empty={"WrapObjectSet", "components"})
            elif tag == "gravity":
                gravity = _floats(child, 3, "Model <gravity>")
                if abs(gravity[2]) > PLANAR_TOL:
                    raise ModelError(f"Model <gravity> {gravity} has a z component "
                                     f"(planar models only)")
            elif tag == "length_units":
                self._units(child, ("meters", "m"))
            elif tag == "force_units":
                self._units(child, ("N", "newtons"))
            elif tag in handlers:
                handlers[tag](child)
            elif tag in UNSUPPORTED_SETS:
                self._unsupported_set(child, UNSUPPORTED_SETS[tag])
            else:
                raise ModelError(f"Model: unsupported element <{tag}> "
                                 f"(the reader does not know it and will not ignore it)")
        joints = self._joints()
        muscles, actuators, contacts, springs = self._forces()
        spheres, half_spaces = self._contact_geometry(contacts)
        return ModelSpec(
            name=self.model.get("name", Path(self.source).stem), source=self.source,
            gravity=tuple(gravity), bodies=tuple(self.bodies), joints=joints,
            muscles=muscles, actuators=actuators, spheres=spheres,
            half_spaces=half_spaces, contacts=contacts, springs=springs)

    @staticmethod
    def _units(elem: ET.Element, allowed: tuple[str, ...]) -> None:
        if (elem.text or "").strip() not in allowed:
            raise ModelError(f"Model <{elem.tag}> {elem.text!r} is not supported "
                             f"(SI units only: {allowed[0]})")

    @staticmethod
    def _objects(set_elem: ET.Element) -> list[ET.Element]:
        objects = set_elem.find("objects")
        if objects is None:  # a plain list such as <components>
            return [c for c in set_elem if c.tag != "groups"]
        return list(objects)

    def _unsupported_set(self, set_elem: ET.Element, why: str) -> None:
        for obj in self._objects(set_elem):
            raise ModelError(f"{obj.tag} '{obj.get('name', '')}' in {set_elem.tag}: {why}")

    # --- bodies and joints -----------------------------------------------------------
    def _body_set(self, set_elem: ET.Element) -> None:
        for obj in self._objects(set_elem):
            if obj.tag != "Body":
                raise ModelError(f"{obj.tag} '{obj.get('name', '')}' in BodySet is not supported "
                                 f"(only Body)")
            p = _Props(obj, {"mass", "mass_center", "inertia"},
                       must_be_empty={"WrapObjectSet", "components"})
            self.bodies.append(BodySpec(obj.get("name"), p.float("mass"),
                                        p.floats("mass_center", 3, (0, 0, 0)),
                                        p.floats("inertia", 6, (0,) * 6)))

    def _joint_set(self, set_elem: ET.Element) -> None:
        for obj in self._objects(set_elem):
            if obj.tag not in JOINT_KINDS:
                raise ModelError(f"{obj.tag} '{obj.get('name', '')}' in JointSet is not supported "
                                 f"(planar models only: PlanarJoint, PinJoint, WeldJoint)")
            self.joint_elems.append(obj)
            frames = obj.find("frames")
            for frame in (list(frames) if frames is not None else []):
                if frame.tag != "PhysicalOffsetFrame":
                    raise ModelError(f"{frame.tag} '{frame.get('name', '')}' in joint "
                                     f"'{obj.get('name')}' is not supported")
                fp = _Props(frame, {"socket_parent", "translation", "orientation"},
                            must_be_empty={"components", "WrapObjectSet"})
                where = f"PhysicalOffsetFrame '{frame.get('name')}' of joint '{obj.get('name')}'"
                angle = _planar_angle(fp.floats("orientation", 3, (0, 0, 0)), where)
                self.offset_frames[(obj.get("name"), frame.get("name"))] = (
                    fp.text("socket_parent"),
                    Offset("", fp.floats("translation", 3, (0, 0, 0)), angle))

    @staticmethod
    def _coordinate_elems(joint: ET.Element) -> list[ET.Element]:
        coords = joint.find("coordinates")
        return list(coords) if coords is not None else []

    def _frame(self, path_text: str, joint: str | None, where: str, depth: int = 0) -> Offset:
        """The body (or ground) a frame path names, with the frame's pose in it."""
        parts = [p for p in path_text.strip().split("/") if p and p not in ("..", ".")]
        body_names = {b.name for b in self.bodies}
        if parts in (["ground"],):
            return Offset(GROUND)
        if len(parts) == 2 and parts[0] == "bodyset" and parts[1] in body_names:
            return Offset(parts[1])
        key = None
        if len(parts) == 3 and parts[0] == "jointset":
            key = (parts[1], parts[2])
        elif len(parts) == 1 and joint is not None:
            key = (joint, parts[0])
        if key is None or key not in self.offset_frames or depth > 20:
            raise ModelError(f"{where}: frame {path_text!r} not found (or not supported)")
        parent_path, local = self.offset_frames[key]
        parent = self._frame(parent_path, key[0], where, depth + 1)
        return _compose(parent, local)

    def _joints(self) -> tuple[JointSpec, ...]:
        joints = []
        children = set()
        for obj in self.joint_elems:
            name = obj.get("name")
            kind = JOINT_KINDS[obj.tag]
            p = _Props(obj, {"socket_parent_frame", "socket_child_frame", "coordinates",
                             "frames", "reverse"}, must_be_empty={"components"})
            p.require_false("reverse", "reversed joints")
            where = f"{obj.tag} '{name}'"
            parent = self._frame(p.text("socket_parent_frame"), name, where)
            child = self._frame(p.text("socket_child_frame"), name, where)
            if child.frame == GROUND or child.frame in children:
                raise ModelError(f"{where}: child body '{child.frame}' already has a parent "
                                 f"(only kinematic trees rooted at ground are supported)")
            children.add(child.frame)
            coord_elems = self._coordinate_elems(obj)
            kinds = JOINT_COORDINATE_KINDS[kind]
            if len(coord_elems) != len(kinds):
                raise ModelError(f"{where}: expected {len(kinds)} coordinates, "
                                 f"found {len(coord_elems)}")
            coords = tuple(self._coordinate(c, k) for c, k in zip(coord_elems, kinds))
            for c in coords:
                self.coordinates[c.name] = c
            joints.append(JointSpec(name, kind, parent, child, coords))
        self._check_tree(joints)
        return tuple(joints)

    def _check_tree(self, joints: list[JointSpec]) -> None:
        reached = {GROUND}
        pending = list(joints)
        while pending:
            ready = [j for j in pending if j.parent.frame in reached]
            if not ready:
                raise ModelError(f"joint '{pending[0].name}': parent '{pending[0].parent.frame}' "
                                 f"is not connected to ground")
            for j in ready:
                reached.add(j.child.frame)
                pending.remove(j)
        for body in self.bodies:
            if body.name not in reached:
                raise ModelError(f"Body '{body.name}' has no joint connecting it to ground")

    def _coordinate(self, elem: ET.Element, kind: str) -> CoordinateSpec:
        p = _Props(elem, {"default_value", "default_speed_value", "range", "clamped", "locked",
                          "prescribed_function", "prescribed", "is_free_to_satisfy_constraints",
                          "motion_type"})
        p.require_false("locked", "locked coordinates")
        p.require_false("prescribed", "prescribed coordinates")
        if p.get("prescribed_function") is not None and len(p.get("prescribed_function")):
            raise ModelError(f"{p.where}: <prescribed_function> is not supported")
        rng = p.floats("range", 2, (-math.pi / 2, math.pi / 2) if kind == "rotational" else (-1, 1))
        return CoordinateSpec(elem.get("name"), kind, (rng[0], rng[1]),
                              p.float("default_value", 0.0), p.float("default_speed_value", 0.0))

    # --- forces ----------------------------------------------------------------------
    def _force_list(self, set_elem: ET.Element) -> None:
        self.forces.extend(self._objects(set_elem))

    def _coordinate_name(self, path_text: str, where: str) -> str:
        name = _last(path_text)
        if name not in self.coordinates:
            raise ModelError(f"{where}: coordinate {path_text!r} not found")
        return name

    def _forces(self):
        muscles, actuators, contacts, springs = [], [], [], []
        for obj in self.forces:
            where = f"{obj.tag} '{obj.get('name', '')}'"
            if obj.tag == "DeGrooteFregly2016Muscle":
                muscles.append(self._muscle(obj))
            elif obj.tag == "CoordinateActuator":
                p = _Props(obj, {"coordinate", "optimal_force", "min_control", "max_control",
                                 "appliesForce"})
                p.require_true("appliesForce", True, "disabled forces")
                actuators.append(CoordinateActuatorSpec(
                    obj.get("name"), self._coordinate_name(p.text("coordinate"), where),
                    p.float("optimal_force", 1.0), p.float("min_control", -math.inf),
                    p.float("max_control", math.inf)))
            elif obj.tag == "SmoothSphereHalfSpaceForce":
                p = _Props(obj, {"socket_sphere", "socket_half_space", "stiffness", "dissipation",
                                 "static_friction", "dynamic_friction", "viscous_friction",
                                 "transition_velocity", "constant_contact_force",
                                 "hertz_smoothing", "hunt_crossley_smoothing", "appliesForce"})
                p.require_true("appliesForce", True, "disabled forces")
                d = SmoothContactSpec("", "", "")
                contacts.append(SmoothContactSpec(
                    obj.get("name"), _last(p.text("socket_sphere")),
                    _last(p.text("socket_half_space")),
                    **{k: p.float(k, getattr(d, k)) for k in (
                        "stiffness", "dissipation", "static_friction", "dynamic_friction",
                        "viscous_friction", "transition_velocity", "constant_contact_force",
                        "hertz_smoothing", "hunt_crossley_smoothing")}))
            elif obj.tag == "SpringGeneralizedForce":
                p = _Props(obj, {"coordinate", "stiffness", "rest_length", "viscosity", "appliesForce"})
                p.require_true("appliesForce", True, "disabled forces")
                springs.append(CoordinateSpringSpec(
                    obj.get("name"), self._coordinate_name(p.text("coordinate"), where),
                    p.float("stiffness", 0.0), p.float("rest_length", 0.0), p.float("viscosity", 0.0)))
            else:
                raise ModelError(f"{where}: force type not supported (supported: "
                                 f"DeGrooteFregly2016Muscle, CoordinateActuator, "
                                 f"SmoothSphereHalfSpaceForce, SpringGeneralizedForce)")
        return tuple(muscles), tuple(actuators), tuple(contacts), tuple(springs)

    def _muscle(self, obj: ET.Element) -> MuscleSpec:
        p = _Props(obj, {"min_control", "max_control", "GeometryPath", "optimal_force",
                         "max_isometric_force", "optimal_fiber_length", "tendon_slack_length",
                         "pennation_angle_at_optimal", "max_contraction_velocity",
                         "ignore_tendon_compliance", "ignore_activation_dynamics",
                         "activation_time_constant", "deactivation_time_constant",
                         "default_activation", "default_normalized_tendon_force",
                         "active_force_width_scale", "fiber_damping",
                         "passive_fiber_strain_at_one_norm_force",
                         "tendon_strain_at_one_norm_force", "ignore_passive_fiber_force",
                         "tendon_compliance_dynamics_mode", "activation_dynamics_smoothing",
                         "appliesForce"})
        p.require_true("appliesForce", True, "disabled forces")
        p.require_false("ignore_activation_dynamics", "activation dynamics are always modelled")
        if p.get("GeometryPath") is None:
            raise ModelError(f"{p.where}: missing <GeometryPath> (only GeometryPath is supported)")
        d = MuscleSpec("", (), 1000.0, 0.1, 0.2, 0.0)
        floats = {k: p.float(k, getattr(d, k)) for k in (
            "max_isometric_force", "optimal_fiber_length", "tendon_slack_length",
            "pennation_angle_at_optimal", "max_contraction_velocity", "activation_time_constant",
            "deactivation_time_constant", "default_activation", "active_force_width_scale",
            "fiber_damping", "passive_fiber_strain_at_one_norm_force",
            "tendon_strain_at_one_norm_force", "activation_dynamics_smoothing", "min_control",
            "max_control")}
        # a compliant tendon is solved in the implicit form whatever tendon_compliance_dynamics_mode says
        return MuscleSpec(obj.get("name"), self._path(p.get("GeometryPath"), p.where),
                          ignore_passive_fiber_force=p.bool("ignore_passive_fiber_force", False),
                          ignore_tendon_compliance=p.bool("ignore_tendon_compliance", False),
                          **floats)

    def _path(self, gp: ET.Element, where: str) -> tuple[PathPointSpec, ...]:
        p = _Props(gp, {"PathPointSet"}, must_be_empty={"PathWrapSet"})
        pps = p.get("PathPointSet")
        points = tuple(self._path_point(pt, where) for pt in (self._objects(pps) if pps is not None else []))
        if sum(pt.kind != "conditional" for pt in points) < 2:
            raise ModelError(f"{where}: a path needs at least two always-active points")
        return points

    def _path_frame(self, path_text: str, where: str) -> str:
        frame = self._frame(path_text, None, where)
        if frame.translation != (0.0, 0.0, 0.0) or frame.angle_z != 0.0:
            raise ModelError(f"{where}: path points must be attached to a body or ground, "
                             f"not to the offset frame {path_text!r}")
        return frame.frame

    def _path_point(self, elem: ET.Element, muscle: str) -> PathPointSpec:
        name = elem.get("name", "")
        where = f"{muscle} {elem.tag} '{name}'"
        if elem.tag == "PathPoint":
            p = _Props(elem, {"socket_parent_frame", "location"})
            return PathPointSpec(name, self._path_frame(p.text("socket_parent_frame"), where),
                                 p.floats("location", 3))
        if elem.tag == "ConditionalPathPoint":
            p = _Props(elem, {"socket_parent_frame", "location", "socket_coordinate", "range"})
            rng = p.floats("range", 2)
            return PathPointSpec(name, self._path_frame(p.text("socket_parent_frame"), where),
                                 p.floats("location", 3),
                                 coordinate=self._coordinate_name(p.text("socket_coordinate"), where),
                                 active_range=(rng[0], rng[1]))
        if elem.tag == "MovingPathPoint":
            axes = ("x", "y", "z")
            p = _Props(elem, {"socket_parent_frame", "location"}
                       | {f"socket_{a}_coordinate" for a in axes} | {f"{a}_location" for a in axes})
            moving = []
            for a in axes:
                fn_elem = p.get(f"{a}_location")
                if fn_elem is None or len(fn_elem) != 1:
                    raise ModelError(f"{where}: <{a}_location> must hold one function")
                moving.append((self._function(fn_elem[0], where),
                               self._coordinate_name(p.text(f"socket_{a}_coordinate"), where)))
            return PathPointSpec(name, self._path_frame(p.text("socket_parent_frame"), where),
                                 moving=tuple(moving))
        raise ModelError(f"{where}: path point type not supported (supported: PathPoint, "
                         f"ConditionalPathPoint, MovingPathPoint)")

    def _function(self, elem: ET.Element, where: str, scale: float = 1.0) -> FunctionSpec:
        fwhere = f"{where} {elem.tag} '{elem.get('name', '')}'"
        if elem.tag == "MultiplierFunction":
            p = _Props(elem, {"function", "scale"})
            inner = p.get("function")
            if inner is None or len(inner) != 1:
                raise ModelError(f"{fwhere}: <function> must hold one function")
            return self._function(inner[0], where, scale * p.float("scale", 1.0))
        if elem.tag == "SimmSpline":
            p = _Props(elem, {"x", "y"})
            x, y = p.floats("x"), p.floats("y")
            if len(x) != len(y) or len(x) < 2 or any(b <= a for a, b in zip(x, x[1:])):
                raise ModelError(f"{fwhere}: needs >= 2 increasing x values and as many y values")
            return FunctionSpec("simm_spline", x, y, scale)
        if elem.tag == "Constant":
            return FunctionSpec("constant", (), (_Props(elem, {"value"}).float("value"),), scale)
        if elem.tag == "LinearFunction":
            return FunctionSpec("linear", (), _Props(elem, {"coefficients"}).floats("coefficients", 2),
                                scale)
        raise ModelError(f"{fwhere}: function type not supported (supported: SimmSpline, "
                         f"MultiplierFunction, Constant, LinearFunction)")

    # --- contact geometry ------------------------------------------------------------
    def _geometry_set(self, set_elem: ET.Element) -> None:
        for obj in self._objects(set_elem):
            if obj.tag not in ("ContactSphere", "ContactHalfSpace"):
                raise ModelError(f"{obj.tag} '{obj.get('name', '')}' in ContactGeometrySet is not "
                                 f"supported (only ContactSphere and ContactHalfSpace)")
            self.geometry[obj.get("name")] = obj

    def _contact_geometry(self, contacts):
        spheres, half_spaces = {}, {}
        for name, obj in self.geometry.items():
            where = f"{obj.tag} '{name}'"
            if obj.tag == "ContactSphere":
                p = _Props(obj, {"socket_frame", "location", "orientation", "radius"})
                frame = self._frame(p.text("socket_frame"), None, where)
                centre = _compose(frame, Offset("", p.floats("location", 3, (0, 0, 0))))
                spheres[name] = SphereSpec(name, frame.frame, centre.translation, p.float("radius"))
            else:
                p = _Props(obj, {"socket_frame", "location", "orientation"})
                frame = self._frame(p.text("socket_frame"), None, where)
                local = Offset("", p.floats("location", 3, (0, 0, 0)),
                               _planar_angle(p.floats("orientation", 3, (0, 0, 0)), where))
                half_spaces[name] = HalfSpaceSpec(name, _compose(frame, local))
        for c in contacts:
            if c.sphere not in spheres:
                raise ModelError(f"SmoothSphereHalfSpaceForce '{c.name}': sphere '{c.sphere}' is "
                                 f"not a ContactSphere of the ContactGeometrySet")
            if c.half_space not in half_spaces:
                raise ModelError(f"SmoothSphereHalfSpaceForce '{c.name}': half-space "
                                 f"'{c.half_space}' is not a ContactHalfSpace of the "
                                 f"ContactGeometrySet")
        used_s = [s for s in spheres.values() if any(c.sphere == s.name for c in contacts)]
        used_h = [h for h in half_spaces.values() if any(c.half_space == h.name for c in contacts)]
        return tuple(used_s), tuple(used_h)
