# Opens deepcap's exports in Blender and checks them against deepcap's own numbers:
#   blender -b --factory-startup --python scripts/blender_import_check.py -- \
#     TAKE.bvh JOINTS.json TAKE.glb OBJ_DIR
# (JOINTS.json: `deepcap pose --joints_out` of the same motion; the BVH in mm, the default).
# Prints one JSON line "BLENDER_CHECK {...}": BVH bones, frames and the largest joint distance
# from deepcap's in mm; the .glb's vertices, shape keys, bones, actions, texture; an OBJ's
# vertices and UV layers. Needs Debian's blender and python3-numpy (not part of setup.sh).
import bpy, json, sys, math
from mathutils import Vector
bvh_path, joints_path, glb_path, obj_dir = sys.argv[sys.argv.index("--") + 1:][:4]
out = {}
import numpy
if not hasattr(numpy, 'bool'): numpy.bool = bool  # Blender 3.4's glTF importer, newer numpy
# Debian 12's Blender 3.4 runs on Python 3.11, whose open() no longer takes mode 'rU' (its BVH
# importer still passes it).
import builtins
_open = builtins.open
builtins.open = lambda f, mode='r', *a, **k: _open(f, mode.replace('U', ''), *a, **k)
bpy.ops.wm.read_factory_settings(use_empty=True)
# BVH: the README's import settings (mm -> m).
bpy.ops.import_anim.bvh(filepath=bvh_path, global_scale=0.001, axis_forward='-Z', axis_up='Y',
                        rotate_mode='NATIVE', update_scene_fps=True, update_scene_duration=True)
arm = [o for o in bpy.context.scene.objects if o.type == 'ARMATURE'][0]
joints = json.load(open(joints_path))
frames = sorted(joints, key=int)
scene = bpy.context.scene
worst = 0.0
for k, f in enumerate(frames):
    scene.frame_set(scene.frame_start + k)
    for bone in arm.pose.bones:
        if bone.name not in joints[f]:
            continue
        x, y, z = joints[f][bone.name]
        expected = Vector((x, -z, y)) / 1000.0  # y up (mm) -> Blender z up (m)
        got = arm.matrix_world @ bone.head
        worst = max(worst, (got - expected).length * 1000.0)
out["bvh_bones"] = len(arm.pose.bones)
out["bvh_frames"] = scene.frame_end - scene.frame_start + 1
out["bvh_fps"] = scene.render.fps / scene.render.fps_base
out["bvh_max_joint_error_mm"] = worst
# glTF
bpy.ops.wm.read_factory_settings(use_empty=True)
bpy.ops.import_scene.gltf(filepath=glb_path)
meshes = [o for o in bpy.context.scene.objects if o.type == 'MESH']
arms = [o for o in bpy.context.scene.objects if o.type == 'ARMATURE']
m = meshes[0]
out["glb_meshes"] = len(meshes)
out["glb_vertices"] = len(m.data.vertices)
out["glb_shape_keys"] = len(m.data.shape_keys.key_blocks) if m.data.shape_keys else 0
out["glb_bones"] = len(arms[0].data.bones) if arms else 0
out["glb_actions"] = len(bpy.data.actions)
out["glb_images"] = [i.size[:] for i in bpy.data.images]
out["glb_vertex_groups"] = len(m.vertex_groups)
# OBJ
bpy.ops.wm.read_factory_settings(use_empty=True)
import glob
f = sorted(glob.glob(obj_dir + "/*.obj"))[0]
try:
    bpy.ops.wm.obj_import(filepath=f)
except AttributeError:
    bpy.ops.import_scene.obj(filepath=f)
o = [o for o in bpy.context.scene.objects if o.type == 'MESH'][0]
out["obj_vertices"] = len(o.data.vertices)
out["obj_uv_layers"] = len(o.data.uv_layers)
print("BLENDER_CHECK " + json.dumps(out))
