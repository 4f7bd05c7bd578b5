# Blender (run by tools/view_blender.sh, `blender -b --python view_blender.py -- GLB PNG SHADING
# VIEW_TRANSFORM`): imports a .glb as File > Import > glTF 2.0 does, with the importer's Shading
# option SHADING ("default": the importer's own), and renders it with Cycles from the file's
# camera, or else from glTF's -z side framing the meshes, in View Transform VIEW_TRANSFORM.
import sys

import bpy
import mathutils

glb, png, shading, view_transform = sys.argv[sys.argv.index("--") + 1:]
bpy.ops.wm.read_factory_settings(use_empty=True)
options = {} if shading == "default" else {"import_shading": shading}
bpy.ops.import_scene.gltf(filepath=glb, **options)
scene = bpy.context.scene
scene.view_settings.view_transform = view_transform
scene.render.engine = "CYCLES"
scene.cycles.device = "CPU"
scene.cycles.samples = 16  # the material is unlit (an emission): few samples converge
scene.cycles.use_denoising = False  # Debian's Blender is built without OpenImageDenoise
scene.render.resolution_x, scene.render.resolution_y = 640, 480
scene.render.resolution_percentage = 100
cameras = [o for o in scene.objects if o.type == "CAMERA"]
if cameras:
    scene.camera = cameras[0]
else:
    # The importer turns glTF's y-up into Blender's z-up: glTF's -z side is Blender's +y.
    corners = [o.matrix_world @ mathutils.Vector(c) for o in scene.objects if o.type == "MESH" for c in o.bound_box]
    lo = mathutils.Vector([min(p[i] for p in corners) for i in range(3)])
    hi = mathutils.Vector([max(p[i] for p in corners) for i in range(3)])
    centre, size = (lo + hi) / 2, (hi - lo).length
    lens = bpy.data.cameras.new("view")
    lens.angle = 0.7
    lens.clip_end = 10 * size
    camera = bpy.data.objects.new("view", lens)
    scene.collection.objects.link(camera)
    camera.location = centre + mathutils.Vector((0, 1.5 * size, 0.15 * size))
    camera.rotation_euler = (centre - camera.location).to_track_quat("-Z", "Y").to_euler()
    scene.camera = camera
scene.render.filepath = png
bpy.ops.render.render(write_still=True)
print(f"view_blender: rendered {png}")
