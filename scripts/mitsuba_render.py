#!/usr/bin/env python3
"""The shared Mitsuba reference tool (../shared/tools/mitsuba_reference.py), with two changes:
a mesh whose OBJ file has no `vn` lines is shaded flat, as caustic shades it; and caustic's
`kind = "rectangle"` objects (which the tool does not know) become Mitsuba rectangles.

SCENE_FORMAT.md: `smooth` interpolates normals "when the OBJ has them"; without them caustic
uses each triangle's own normal. The shared tool passes Mitsuba `face_normals = false` for such
a mesh, and Mitsuba then computes smooth vertex normals: a different model (on the glass
dragon, +0.85% in mean and a relMSE of 0.39 between the two). Same arguments as the tool.
"""
import importlib.util, os, sys
import numpy as np

HERE = os.path.dirname(os.path.abspath(__file__))
MITSUBA_TOOL = os.environ.get("MITSUBA_REFERENCE",
                              os.path.join(HERE, "..", "..", "shared", "tools", "mitsuba_reference.py"))


def obj_has_normals(path):
    """Whether the OBJ file declares any vertex normal."""
    with open(path, "rb") as f:
        return any(line.startswith(b"vn ") for line in f)


def flat_meshes(doc, scene_dir):
    """Indices of the scene's mesh objects that caustic shades flat (their OBJ has no normals)."""
    return [i for i, o in enumerate(doc.get("objects", []))
            if o.get("kind") == "mesh" and not obj_has_normals(os.path.join(scene_dir, o["file"]))]


def load_tool():
    spec = importlib.util.spec_from_file_location("mitsuba_reference", MITSUBA_TOOL)
    tool = importlib.util.module_from_spec(spec)
    spec.loader.exec_module(tool)
    shape_of = tool.shape_of

    def rectangle(T, obj, mat):
        """caustic's rectangle center +- u/2 +- v/2, facing u x v: Mitsuba's [-1, 1]^2 in xy
        (facing +z) taken there by the matrix whose columns are u/2, v/2 and the unit normal."""
        c, u, v = (np.array([float(x) for x in obj[k]]) for k in ("center", "u", "v"))
        n = np.cross(u, v)
        m = np.identity(4)
        m[:3, 0], m[:3, 1], m[:3, 2], m[:3, 3] = u / 2, v / 2, n / np.linalg.norm(n), c
        s = {"type": "rectangle", "to_world": T(m), "bsdf": tool.bsdf_of(mat)}
        if mat["kind"] == "emissive":
            s["emitter"] = {"type": "area", "radiance": tool.rgb(mat["radiance"])}
        return s

    def shape_as_caustic_shades_it(T, obj, mat, scene_dir):
        if obj["kind"] == "rectangle":
            if obj.get("transform"):
                raise tool.Unsupported("transformed rectangles")
            return rectangle(T, obj, mat)
        s = shape_of(T, obj, mat, scene_dir)
        if obj["kind"] == "mesh" and not obj_has_normals(os.path.join(scene_dir, obj["file"])):
            s["face_normals"] = True
        return s

    tool.shape_of = shape_as_caustic_shades_it
    return tool


if __name__ == "__main__":
    load_tool().main()
