#!/usr/bin/env python3
"""Writes the project's own scenes into scenes/ (see scenes/README.md).

Standard library only. Each scene is a glTF 2.0 .gltf file with one embedded
(base64) buffer: float positions, normals and TEXCOORD_0, uint16 indices.
glTF is Y-up and in metres. Every scene records its exact light parameters
(and, for the closed-form scenes, the formula to test against) in
asset.extras.scene, so that tests read them instead of repeating them.

    python3 scripts/make_scenes.py            # writes scenes/*.gltf
    python3 scripts/make_scenes.py --out DIR  # somewhere else
"""

import argparse
import base64
import json
import math
import os
import struct


def sub(a, b):
    return [a[i] - b[i] for i in range(3)]


def add(a, b):
    return [a[i] + b[i] for i in range(3)]


def scale(a, s):
    return [x * s for x in a]


def cross(a, b):
    return [a[1] * b[2] - a[2] * b[1], a[2] * b[0] - a[0] * b[2], a[0] * b[1] - a[1] * b[0]]


def dot(a, b):
    return sum(a[i] * b[i] for i in range(3))


def normalize(a):
    n = math.sqrt(dot(a, a))
    return [x / n for x in a]


class Geometry:
    """Triangles with per-vertex positions, normals and UVs; counter-clockwise = front."""

    def __init__(self):
        self.positions, self.normals, self.uvs, self.triangles = [], [], [], []

    def quad(self, corner, edge_u, edge_v, nu=1, nv=1, flip=False):
        """A grid of nu x nv cells over corner + s*edge_u + t*edge_v; front = edge_u x edge_v (or the back with flip)."""
        normal = normalize(cross(edge_u, edge_v))
        if flip:
            normal = scale(normal, -1)
        base = len(self.positions)
        for j in range(nv + 1):
            for i in range(nu + 1):
                s, t = i / nu, j / nv
                self.positions.append(add(corner, add(scale(edge_u, s), scale(edge_v, t))))
                self.normals.append(normal)
                self.uvs.append([s, 1 - t])
        for j in range(nv):
            for i in range(nu):
                a = base + j * (nu + 1) + i
                b, c, d = a + 1, a + nu + 2, a + nu + 1
                if flip:
                    self.triangles += [(a, c, b), (a, d, c)]
                else:
                    self.triangles += [(a, b, c), (a, c, d)]
        return self

    def box(self, center, size, n=1, inward=False):
        """An axis-aligned box, one flat quad grid per side (outward normals, or inward)."""
        hx, hy, hz = size[0] / 2, size[1] / 2, size[2] / 2
        cx, cy, cz = center
        sides = [  # corner, edge_u, edge_v with edge_u x edge_v pointing out
            ([cx + hx, cy - hy, cz + hz], [0, 0, -2 * hz], [0, 2 * hy, 0]),  # +X
            ([cx - hx, cy - hy, cz - hz], [0, 0, 2 * hz], [0, 2 * hy, 0]),  # -X
            ([cx - hx, cy + hy, cz + hz], [2 * hx, 0, 0], [0, 0, -2 * hz]),  # +Y
            ([cx - hx, cy - hy, cz - hz], [2 * hx, 0, 0], [0, 0, 2 * hz]),  # -Y
            ([cx - hx, cy - hy, cz + hz], [2 * hx, 0, 0], [0, 2 * hy, 0]),  # +Z
            ([cx + hx, cy - hy, cz - hz], [-2 * hx, 0, 0], [0, 2 * hy, 0]),  # -Z
        ]
        for corner, eu, ev in sides:
            self.quad(corner, eu, ev, n, n, flip=inward)
        return self


def floor_plane(size_x, size_z, n, y=0.0, center=(0.0, 0.0)):
    """A horizontal plane facing +Y, n x n cells."""
    cx, cz = center
    # edge_u = +Z, edge_v = +X gives +Z x +X = +Y.
    return Geometry().quad([cx - size_x / 2, y, cz - size_z / 2], [0, 0, size_z], [size_x, 0, 0], n, n)


def ceiling_square(size, y, center=(0.0, 0.0)):
    """A horizontal square facing -Y (down), e.g. an area light."""
    cx, cz = center
    return Geometry().quad([cx - size / 2, y, cz - size / 2], [size, 0, 0], [0, 0, size], 1, 1)


def rotation_to(direction):
    """Quaternion (x, y, z, w) turning the light's -Z onto `direction` (glTF lights shine along -Z)."""
    d = normalize(direction)
    z = [0.0, 0.0, -1.0]
    c = dot(z, d)
    if c < -1 + 1e-12:
        return [1.0, 0.0, 0.0, 0.0]  # half turn about X
    axis = cross(z, d)
    w = math.sqrt((1 + c) / 2)
    s = 1 / (2 * w)
    return [axis[0] * s, axis[1] * s, axis[2] * s, w]


class Scene:
    def __init__(self, description):
        self.description = description
        self.bin = bytearray()
        self.j = {
            "asset": {"version": "2.0", "generator": "scripts/make_scenes.py",
                      "extras": {"scene": {"description": description, "units": "metres, Y up",
                                           "lights": [], "emitters": []}}},
            "scene": 0, "scenes": [{"name": "scene", "nodes": []}], "nodes": [], "meshes": [],
            "materials": [], "accessors": [], "bufferViews": [], "extensionsUsed": [],
        }
        self.materials = {}

    @property
    def extras(self):
        return self.j["asset"]["extras"]["scene"]

    def use(self, extension):
        if extension not in self.j["extensionsUsed"]:
            self.j["extensionsUsed"].append(extension)

    def material(self, name, albedo, emission=None, strength=1.0):
        if name in self.materials:
            return self.materials[name]
        m = {"name": name, "pbrMetallicRoughness": {"baseColorFactor": list(albedo) + [1.0],
                                                     "metallicFactor": 0.0, "roughnessFactor": 1.0}}
        if emission is not None:
            m["emissiveFactor"] = list(emission)
            if strength != 1.0:
                m["extensions"] = {"KHR_materials_emissive_strength": {"emissiveStrength": strength}}
                self.use("KHR_materials_emissive_strength")
        self.j["materials"].append(m)
        self.materials[name] = len(self.j["materials"]) - 1
        return self.materials[name]

    def _view(self, data, target):
        while len(self.bin) % 4:
            self.bin.append(0)
        offset = len(self.bin)
        self.bin += data
        self.j["bufferViews"].append({"buffer": 0, "byteOffset": offset, "byteLength": len(data), "target": target})
        return len(self.j["bufferViews"]) - 1

    def _accessor(self, rows, type_name, minmax=False):
        flat = [float(x) for row in rows for x in row]
        view = self._view(struct.pack("<%df" % len(flat), *flat), 34962)
        a = {"bufferView": view, "componentType": 5126, "count": len(rows), "type": type_name}
        if minmax:
            # Bounds of the float32 values as stored.
            stored = [struct.unpack("<f", struct.pack("<f", x))[0] for x in flat]
            k = len(rows[0])
            a["min"] = [min(stored[i::k]) for i in range(k)]
            a["max"] = [max(stored[i::k]) for i in range(k)]
        self.j["accessors"].append(a)
        return len(self.j["accessors"]) - 1

    def mesh(self, name, geometry, material, translation=None):
        g = geometry
        assert len(g.positions) < 65536
        flat = [i for t in g.triangles for i in t]
        indices = self._view(struct.pack("<%dH" % len(flat), *flat), 34963)
        self.j["accessors"].append({"bufferView": indices, "componentType": 5123, "count": len(flat), "type": "SCALAR"})
        index_accessor = len(self.j["accessors"]) - 1
        primitive = {"attributes": {"POSITION": self._accessor(g.positions, "VEC3", True),
                                    "NORMAL": self._accessor(g.normals, "VEC3"),
                                    "TEXCOORD_0": self._accessor(g.uvs, "VEC2")},
                     "indices": index_accessor, "material": material, "mode": 4}
        self.j["meshes"].append({"name": name, "primitives": [primitive]})
        node = {"name": name, "mesh": len(self.j["meshes"]) - 1}
        if translation:
            node["translation"] = list(translation)
        return self.node(node)

    def node(self, node):
        self.j["nodes"].append(node)
        self.j["scenes"][0]["nodes"].append(len(self.j["nodes"]) - 1)
        return len(self.j["nodes"]) - 1

    def light(self, name, kind, intensity, color=(1.0, 1.0, 1.0), position=None, direction=None,
              inner=None, outer=None, range_m=None):
        self.use("KHR_lights_punctual")
        lights = self.j.setdefault("extensions", {}).setdefault("KHR_lights_punctual", {}).setdefault("lights", [])
        light = {"name": name, "type": kind, "color": list(color), "intensity": intensity}
        record = {"name": name, "type": kind, "color": list(color),
                  "intensity": intensity, "intensity_unit": "lux" if kind == "directional" else "candela"}
        if kind == "spot":
            light["spot"] = {"innerConeAngle": inner, "outerConeAngle": outer}
            record.update(inner_cone_angle=inner, outer_cone_angle=outer)
        if range_m:
            light["range"] = range_m
            record["range"] = range_m
        lights.append(light)
        node = {"name": name, "extensions": {"KHR_lights_punctual": {"light": len(lights) - 1}}}
        if position is not None:
            node["translation"] = list(position)
            record["position"] = list(position)
        if direction is not None:
            node["rotation"] = rotation_to(direction)
            record["direction"] = normalize(direction)
        self.node(node)
        self.extras["lights"].append(record)

    def emitter(self, name, size, y, radiance, center=(0.0, 0.0)):
        """A square area light facing down: emissiveFactor (1,1,1) x strength = radiance in nits."""
        material = self.material(name, (0.0, 0.0, 0.0), (1.0, 1.0, 1.0), radiance)
        self.mesh(name, ceiling_square(size, y, center), material)
        cx, cz = center
        self.extras["emitters"].append({
            "name": name, "radiance_nits": radiance, "facing": [0, -1, 0], "height": y, "size": size,
            "center": [cx, y, cz]})

    def write(self, path):
        while len(self.bin) % 4:
            self.bin.append(0)
        self.j["buffers"] = [{"byteLength": len(self.bin),
                              "uri": "data:application/octet-stream;base64," + base64.b64encode(bytes(self.bin)).decode()}]
        if not self.j["extensionsUsed"]:
            del self.j["extensionsUsed"]
        with open(path, "w") as f:
            json.dump(self.j, f, indent=1)
            f.write("\n")


# ---------------------------------------------------------------- scenes

def demo():
    s = Scene("Default demo: a 10 m x 10 m floor with boxes, pillars and a wall, lit by a low sun "
              "(hard shadows), an emissive ceiling panel (soft shadows) and a point light.")
    floor = s.material("floor", (0.7, 0.7, 0.7))
    stone = s.material("stone", (0.8, 0.75, 0.65))
    red = s.material("red", (0.8, 0.2, 0.15))
    blue = s.material("blue", (0.2, 0.3, 0.8))
    s.mesh("floor", floor_plane(10, 10, 20), floor)
    s.mesh("wall", Geometry().box([0, 1.5, -4.5], [8, 3, 0.3], 4), stone)
    s.mesh("box_red", Geometry().box([-2.5, 0.5, -1], [1, 1, 1], 2), red)
    s.mesh("box_blue", Geometry().box([1.5, 0.75, 1.5], [1.5, 1.5, 1.5], 2), blue)
    s.mesh("box_low", Geometry().box([3.2, 0.25, -2], [1.2, 0.5, 2], 2), stone)
    for k, (x, z) in enumerate([(-3.5, 2.5), (-1.5, 3.5), (0.5, -2.5), (3.5, 3.5)]):
        s.mesh("pillar_%d" % k, Geometry().box([x, 1.25, z], [0.3, 2.5, 0.3], 2), stone)
    s.light("sun", "directional", 8.0, color=(1.0, 0.95, 0.85), direction=[0.5, -0.8, 0.35])
    s.light("lamp", "point", 20.0, color=(1.0, 0.8, 0.6), position=[-2.0, 2.2, 2.0])
    s.emitter("panel", 1.5, 3.2, 30.0, center=(1.5, -1.0))
    return s


def hard_shadow():
    s = Scene("Hard shadow: a 4 m plane, a 1 m box on it, a point light 3 m up and off to the side.")
    s.mesh("plane", floor_plane(4, 4, 8), s.material("white", (0.8, 0.8, 0.8)))
    s.mesh("box", Geometry().box([0, 0.5, 0], [1, 1, 1]), s.material("grey", (0.5, 0.5, 0.5)))
    s.light("point", "point", 50.0, position=[1.0, 3.0, 0.5])
    return s


def soft_shadow():
    s = Scene("Soft shadow: a 4 m plane, a 1 m box on it, a 1 m emissive square 2.5 m up facing down.")
    s.mesh("plane", floor_plane(4, 4, 8), s.material("white", (0.8, 0.8, 0.8)))
    s.mesh("box", Geometry().box([0, 0.5, 0], [1, 1, 1]), s.material("grey", (0.5, 0.5, 0.5)))
    s.emitter("area", 1.0, 2.5, 20.0, center=(0.6, 0.3))
    return s


def small_occluders():
    s = Scene("Small occluders: a 4 m plane under a 9 x 9 grid of thin 1 m posts (2 cm square), each "
              "topped by a 15 cm leaf, lit by a slanted sun: many small, sharp shadows.")
    s.mesh("plane", floor_plane(4, 4, 8), s.material("white", (0.8, 0.8, 0.8)))
    wood = s.material("wood", (0.5, 0.35, 0.2))
    leaf = s.material("leaf", (0.2, 0.6, 0.2))
    posts, leaves = Geometry(), Geometry()
    for i in range(9):
        for k in range(9):
            x, z = -1.6 + 0.4 * i, -1.6 + 0.4 * k
            posts.box([x, 0.5, z], [0.02, 1.0, 0.02])
            leaves.box([x, 1.005, z], [0.15, 0.01, 0.15])
    s.mesh("posts", posts, wood)
    s.mesh("leaves", leaves, leaf)
    s.light("sun", "directional", 5.0, direction=[0.4, -1.0, 0.25])
    return s


def plane_point():
    s = Scene("Closed form: a 4 m plane (y = 0, facing up) under a point light of I = 100 cd at height h = 2 m.")
    s.mesh("plane", floor_plane(4, 4, 8), s.material("white", (1.0, 1.0, 1.0)))
    s.light("point", "point", 100.0, position=[0.0, 2.0, 0.0])
    s.extras["closed_form"] = "E(x, z) = I h / (x^2 + z^2 + h^2)^(3/2) lux; E(0, 0) = I / h^2 = 25 lux"
    return s


def plane_spot():
    s = Scene("Closed form: a 4 m plane under a spot light pointing straight down from h = 2 m, "
              "I = 200 cd, innerConeAngle 0.3 rad, outerConeAngle 0.6 rad.")
    s.mesh("plane", floor_plane(4, 4, 8), s.material("white", (1.0, 1.0, 1.0)))
    s.light("spot", "spot", 200.0, position=[0.0, 2.0, 0.0], direction=[0.0, -1.0, 0.0], inner=0.3, outer=0.6)
    s.extras["closed_form"] = (
        "theta = atan(r / h), r = sqrt(x^2 + z^2); E = I h / (r^2 + h^2)^(3/2) * f(theta), where "
        "f = 1 for theta <= inner, 0 for theta >= outer, else the KHR_lights_punctual falloff: "
        "t = (cos(theta) - cos(outer)) / (cos(inner) - cos(outer)), f = t^2")
    return s


def plane_directional():
    d = [0.0, -math.cos(math.radians(30)), -math.sin(math.radians(30))]
    s = Scene("Closed form: a 4 m plane under a directional light of 10 lux, 30 degrees from the vertical.")
    s.mesh("plane", floor_plane(4, 4, 8), s.material("white", (1.0, 1.0, 1.0)))
    s.light("sun", "directional", 10.0, direction=d)
    s.extras["closed_form"] = "E = 10 cos(30 deg) = 8.660254037844386 lux everywhere on the plane"
    return s


def plane_area():
    s = Scene("Closed form: a 4 m plane under a 1 m x 1 m emissive square of L = 10 nits at h = 1 m, facing down.")
    s.mesh("plane", floor_plane(4, 4, 8), s.material("white", (1.0, 1.0, 1.0)))
    s.emitter("area", 1.0, 1.0, 10.0)
    a, h, L = 0.5, 1.0, 10.0
    x = a / h
    e0 = 2 * L * 2 * (x / math.sqrt(1 + x * x)) * math.atan(x / math.sqrt(1 + x * x))
    s.extras["closed_form"] = (
        "Below the centre of a 2a x 2b rectangle of radiance L at height h, with X = a/h, Y = b/h: "
        "E = 2 L [X / sqrt(1 + X^2) atan(Y / sqrt(1 + X^2)) + Y / sqrt(1 + Y^2) atan(X / sqrt(1 + Y^2))]")
    s.extras["expected_irradiance_below_centre_lux"] = e0
    return s


def closed_box():
    s = Scene("Closed form: the inside of a closed 2 m cube (inward-facing walls, albedo 0.5) with a "
              "point light of I = 10 cd at its centre.")
    s.mesh("box", Geometry().box([0.0, 1.0, 0.0], [2.0, 2.0, 2.0], 4, inward=True), s.material("grey", (0.5, 0.5, 0.5)))
    s.light("point", "point", 10.0, position=[0.0, 1.0, 0.0])
    area, rho, power = 24.0, 0.5, 4 * math.pi * 10.0
    s.extras["closed_form"] = (
        "Direct: E = I cos(theta) / d^2, 10 lux at the centre of each wall (d = 1 m). "
        "Energy balance of a closed diffuse enclosure: mean total irradiance = Phi / (A (1 - rho)), "
        "Phi = 4 pi I, A = 24 m^2, rho = 0.5; mean direct irradiance = Phi / A")
    s.extras["mean_direct_irradiance_lux"] = power / area
    s.extras["mean_total_irradiance_lux"] = power / (area * (1 - rho))
    return s


def cube():
    s = Scene("A 1 m cube resting on nothing, 24 vertices (one quad per side, flat normals), "
              "for chart seam tests; a directional light so that it can be baked.")
    s.mesh("cube", Geometry().box([0.0, 0.5, 0.0], [1.0, 1.0, 1.0]), s.material("white", (0.8, 0.8, 0.8)))
    s.light("sun", "directional", 5.0, direction=[0.3, -1.0, 0.2])
    return s


SCENES = {
    "demo": demo, "hard_shadow": hard_shadow, "soft_shadow": soft_shadow, "small_occluders": small_occluders,
    "plane_point": plane_point, "plane_spot": plane_spot, "plane_directional": plane_directional,
    "plane_area": plane_area, "closed_box": closed_box, "cube": cube,
}


def main():
    parser = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    parser.add_argument("--out", default=os.path.join(os.path.dirname(os.path.abspath(__file__)), "..", "scenes"))
    args = parser.parse_args()
    os.makedirs(args.out, exist_ok=True)
    for name, make in SCENES.items():
        path = os.path.join(args.out, name + ".gltf")
        make().write(path)
        print(path)


if __name__ == "__main__":
    main()
