#!/usr/bin/env python3
"""The Mesa llvmpipe peer: draws a scene's mesh dump (scenes/NAME.mesh.json + KEY.mesh.bin, written
by generate-scenes.mjs from the same three.js objects as the other renderers' files) through
moderngl on a headless EGL context, into an RGBA8 + depth framebuffer object.

The shaders are three.js r187's MeshPhongMaterial maths (shared/SHADING.md §T2-T3: Lambert diffuse
/ pi, normalised Blinn-Phong with the exp2 Schlick-Fresnel, point-light decay with the 0.01 floor,
the sRGB encode with exponent 0.41666), so the pictures can be compared pixel for pixel:
  phong    per-fragment lighting with the interpolated, renormalised vertex normal;
  gouraud  the same model evaluated per vertex, the linear result interpolated and encoded per pixel;
  flat     per-fragment lighting with the face normal from screen-space derivatives
           (normalize(cross(dFdx(P), dFdy(P))), as three.js's flatShading).
Depth test on (LEQUAL, as three.js), back faces culled (CCW front). Lights are in view space.

One frame = clear + the draws + glReadPixels of the whole RGBA8 image into a preallocated buffer
(which waits for the rasteriser to finish): the same work three.js's frame and shadekit's bench do.

Modes:
  llvmpipe_peer.py SCENE.mesh.json --size WxH [--camera NAME] [--frames N] [--warmup K] [--warmup-ms T] [-o PNG]
      one JSON line, like `shadekit bench`;
  llvmpipe_peer.py --serve
      JSON lines on stdin/stdout for bench/run (one context for the whole run).
"""

import os

# Before EGL is loaded: llvmpipe, whatever else the machine has.
os.environ.setdefault("LIBGL_ALWAYS_SOFTWARE", "1")

import argparse  # noqa: E402
import json  # noqa: E402
import statistics  # noqa: E402
import sys  # noqa: E402
import time  # noqa: E402
from pathlib import Path  # noqa: E402

import moderngl  # noqa: E402
import numpy as np  # noqa: E402

COMMON = """
const float RECIPROCAL_PI = 0.3183098861837907;
uniform vec3 u_diffuse;
uniform vec3 u_specular;
uniform vec3 u_emissive;
uniform float u_shininess;
uniform vec3 u_ambient;
#if NUM_DIR > 0
uniform vec3 u_dir_direction[NUM_DIR];
uniform vec3 u_dir_color[NUM_DIR];
#endif
#if NUM_POINT > 0
uniform vec3 u_point_position[NUM_POINT];
uniform vec3 u_point_color[NUM_POINT];
uniform float u_point_distance[NUM_POINT];
uniform float u_point_decay[NUM_POINT];
#endif

void direct(vec3 L, vec3 C, vec3 N, vec3 V, inout vec3 diffuse, inout vec3 specular) {
    float NL = clamp(dot(N, L), 0.0, 1.0);
    vec3 E = NL * C;
    diffuse += E * (RECIPROCAL_PI * u_diffuse);
    vec3 H = normalize(L + V);
    float NH = clamp(dot(N, H), 0.0, 1.0);
    float VH = clamp(dot(V, H), 0.0, 1.0);
    float f = exp2((-5.55473 * VH - 6.98316) * VH);
    vec3 F = u_specular * (1.0 - f) + vec3(f);
    float D = RECIPROCAL_PI * (u_shininess * 0.5 + 1.0) * pow(NH, u_shininess);
    specular += E * F * (0.25 * D);
}

// Linear outgoing light at view-space position P with unit normal N (three.js's order:
// point lights, then directional, then the ambient irradiance).
vec3 shade(vec3 N, vec3 P) {
    vec3 V = normalize(-P);
    vec3 diffuse = vec3(0.0);
    vec3 specular = vec3(0.0);
#if NUM_POINT > 0
    for (int i = 0; i < NUM_POINT; i++) {
        vec3 l = u_point_position[i] - P;
        float d = length(l);
        float a = 1.0 / max(pow(d, u_point_decay[i]), 0.01);
        if (u_point_distance[i] > 0.0) {
            float t = clamp(1.0 - pow(d / u_point_distance[i], 4.0), 0.0, 1.0);
            a *= t * t;
        }
        direct(normalize(l), u_point_color[i] * a, N, V, diffuse, specular);
    }
#endif
#if NUM_DIR > 0
    for (int i = 0; i < NUM_DIR; i++) direct(u_dir_direction[i], u_dir_color[i], N, V, diffuse, specular);
#endif
    return diffuse + u_ambient * (RECIPROCAL_PI * u_diffuse) + specular + u_emissive;
}

vec3 encode_srgb(vec3 c) {
    vec3 hi = 1.055 * pow(c, vec3(0.41666)) - 0.055;
    return mix(hi, 12.92 * c, vec3(lessThanEqual(c, vec3(0.0031308))));
}
"""

SHADERS = {
    "phong": (
        """
in vec3 in_position;
in vec3 in_normal;
uniform mat4 u_view;
uniform mat4 u_projection;
out vec3 v_normal;
out vec3 v_position;
void main() {
    vec4 p = u_view * vec4(in_position, 1.0);
    v_position = p.xyz;
    v_normal = normalize(mat3(u_view) * in_normal);
    gl_Position = u_projection * p;
}""",
        """
in vec3 v_normal;
in vec3 v_position;
out vec4 f_color;
void main() {
    f_color = vec4(encode_srgb(shade(normalize(v_normal), v_position)), 1.0);
}""",
    ),
    "flat": (
        """
in vec3 in_position;
uniform mat4 u_view;
uniform mat4 u_projection;
out vec3 v_position;
void main() {
    vec4 p = u_view * vec4(in_position, 1.0);
    v_position = p.xyz;
    gl_Position = u_projection * p;
}""",
        """
in vec3 v_position;
out vec4 f_color;
void main() {
    vec3 N = normalize(cross(dFdx(v_position), dFdy(v_position)));
    f_color = vec4(encode_srgb(shade(N, v_position)), 1.0);
}""",
    ),
    "gouraud": (
        """
in vec3 in_position;
in vec3 in_normal;
uniform mat4 u_view;
uniform mat4 u_projection;
out vec3 v_color;
void main() {
    vec4 p = u_view * vec4(in_position, 1.0);
    v_color = shade(normalize(mat3(u_view) * in_normal), p.xyz);
    gl_Position = u_projection * p;
}""",
        """
in vec3 v_color;
out vec4 f_color;
void main() {
    f_color = vec4(encode_srgb(v_color), 1.0);
}""",
    ),
}


def parse_size(text):
    try:
        w, h = (int(v) for v in text.lower().split("x"))
    except ValueError:
        raise argparse.ArgumentTypeError(f"size must be WxH, got {text!r}")
    if w <= 0 or h <= 0:
        raise argparse.ArgumentTypeError(f"size must be positive, got {text!r}")
    return w, h


def camera_for(header, width, height):
    """The camera whose aspect is the image's (the generator writes one per aspect)."""
    aspect = width / height
    for name, cam in header["cameras"].items():
        if abs(cam["aspect"] - aspect) < 1e-3:
            return name
    raise ValueError(f"{header['scene']}: no camera for aspect {width}x{height} (have {', '.join(header['cameras'])})")


def mat4(values):
    """Column-major 16 floats (three.js Matrix4.toArray) as a numpy 4x4 (row, column)."""
    return np.array(values, dtype=np.float64).reshape(4, 4).T


class Peer:
    def __init__(self):
        self.ctx = moderngl.create_context(standalone=True, backend="egl", require=330)
        info = self.ctx.info
        self.renderer = info["GL_RENDERER"]
        if "llvmpipe" not in self.renderer:
            raise RuntimeError(f"GL_RENDERER is {self.renderer!r}, not llvmpipe (is LIBGL_ALWAYS_SOFTWARE=1 honoured?)")
        self.info = {
            "GL_RENDERER": self.renderer,
            "GL_VERSION": info["GL_VERSION"],
            "GL_VENDOR": info["GL_VENDOR"],
            "moderngl": moderngl.__version__,
            "numpy": np.__version__,
            "LP_NUM_THREADS": os.environ.get("LP_NUM_THREADS"),
        }
        self.scene = None

    # ------------------------------------------------------------------ loading

    def unload(self):
        if self.scene is None:
            return
        for obj in self.scene["release"]:
            obj.release()
        self.scene = None

    def load(self, header_path, camera):
        """Reads the dump and uploads it; returns the time it took (no frame drawn)."""
        self.unload()
        t0 = time.perf_counter()
        header_path = Path(header_path)
        header = json.loads(header_path.read_text())
        blob = np.fromfile(header_path.parent / header["bin"], dtype=np.uint8)
        arrays = {}
        for key, spec in header["arrays"].items():
            dtype = np.dtype(spec["dtype"])
            count = int(np.prod(spec["shape"]))
            arrays[key] = blob[spec["offset"] : spec["offset"] + count * dtype.itemsize].view(dtype)
        if camera not in header["cameras"]:
            raise ValueError(f"{header['scene']}: no camera {camera!r} (have {', '.join(header['cameras'])})")
        cam = header["cameras"][camera]
        lights = header["lights"]
        ndir, npoint = len(lights["directional"]), len(lights["point"])
        vs, fs = SHADERS[header["shading"]]
        defines = f"#version 330\n#define NUM_DIR {ndir}\n#define NUM_POINT {npoint}\n"
        prog = self.ctx.program(vertex_shader=defines + COMMON + vs, fragment_shader=defines + COMMON + fs)

        # Uniforms: camera, lights in view space (three.js: positions by the view matrix,
        # directions by its rotation, normalised on the CPU).
        view = mat4(cam["view"])
        prog["u_view"].write(np.asarray(cam["view"], dtype="f4").tobytes())
        prog["u_projection"].write(np.asarray(cam["projection"], dtype="f4").tobytes())
        prog["u_ambient"].value = tuple(lights["ambient"])
        def put(name, values):  # arrays of any length (glUniform*v, tightly packed)
            prog[name].write(np.asarray(values, dtype="f4").tobytes())

        if ndir:
            dirs = [view[:3, :3] @ np.array(d["direction"]) for d in lights["directional"]]
            put("u_dir_direction", [d / np.linalg.norm(d) for d in dirs])
            put("u_dir_color", [d["color"] for d in lights["directional"]])
        if npoint:
            put("u_point_position", [(view @ np.array([*p["position"], 1.0]))[:3] for p in lights["point"]])
            put("u_point_color", [p["color"] for p in lights["point"]])
            put("u_point_distance", [p["distance"] for p in lights["point"]])
            put("u_point_decay", [p["decay"] for p in lights["point"]])

        vbo_p = self.ctx.buffer(arrays["positions"].tobytes())
        vbo_n = self.ctx.buffer(arrays["normals"].tobytes())
        ibo = self.ctx.buffer(arrays["indices"].tobytes())
        content = [(vbo_p, "3f", "in_position")]
        if "in_normal" in prog:
            content.append((vbo_n, "3f", "in_normal"))
        vao = self.ctx.vertex_array(prog, content, index_buffer=ibo, index_element_size=4)
        for m in header["materials"]:
            if m["side"] != "front":
                raise ValueError(f"{header['scene']}: material side {m['side']!r}: only front is drawn here")
        bg = header["background"]
        self.scene = {
            "header": header,
            "prog": prog,
            "vao": vao,
            "clear": tuple(c / 255 for c in bg),
            "draws": [(d["first"], d["count"], header["materials"][d["material"]]) for d in header["draws"]],
            "release": [vao, ibo, vbo_n, vbo_p, prog],
            "fbo": None,
        }
        return (time.perf_counter() - t0) * 1000

    def resize(self, width, height):
        s = self.scene
        if s["fbo"] is not None and s["size"] == (width, height):
            return
        if s["fbo"] is not None:
            for obj in s["fbo_parts"]:
                obj.release()
        color = self.ctx.renderbuffer((width, height), components=4, dtype="f1")
        depth = self.ctx.depth_renderbuffer((width, height))
        fbo = self.ctx.framebuffer(color_attachments=[color], depth_attachment=depth)
        s["fbo"], s["fbo_parts"], s["size"] = fbo, [fbo, depth, color], (width, height)
        s["pixels"] = bytearray(width * height * 4)
        s["release"] = s["fbo_parts"] + s["release"]

    # ------------------------------------------------------------------ frames

    def frame(self):
        s = self.scene
        ctx, prog, vao, fbo = self.ctx, s["prog"], s["vao"], s["fbo"]
        fbo.use()
        ctx.enable(moderngl.DEPTH_TEST | moderngl.CULL_FACE)
        ctx.depth_func = "<="
        ctx.front_face = "ccw"
        ctx.cull_face = "back"
        fbo.clear(*s["clear"], 1.0, depth=1.0)
        for first, count, m in s["draws"]:
            prog["u_diffuse"].value = tuple(m["diffuse"])
            prog["u_specular"].value = tuple(m["specular"])
            prog["u_emissive"].value = tuple(m["emissive"])
            prog["u_shininess"].value = float(m["shininess"])
            vao.render(moderngl.TRIANGLES, vertices=count, first=first)
        fbo.read_into(s["pixels"], components=4, alignment=1)

    def bench(self, header_path, width, height, frames, warmup, camera=None, png=None, warmup_ms=0):
        header = json.loads(Path(header_path).read_text())
        camera = camera or camera_for(header, width, height)
        upload_ms = self.load(header_path, camera)
        t0 = time.perf_counter()
        self.resize(width, height)
        self.frame()  # first frame: shader compilation (llvmpipe compiles at first draw)
        first_ms = (time.perf_counter() - t0) * 1000
        # K warm-up frames, and more until warmup_ms have passed.
        warm_start, warmup_frames = time.perf_counter(), 0
        while warmup_frames < warmup or (time.perf_counter() - warm_start) * 1000 < warmup_ms:
            self.frame()
            warmup_frames += 1
        times = []
        for _ in range(frames):
            t = time.perf_counter()
            self.frame()
            times.append((time.perf_counter() - t) * 1000)
        if png:
            self.write_png(png)
        result = {
            "scene": header["scene"],
            "width": width,
            "height": height,
            "camera": camera,
            "triangles": header["triangles"],
            "frames": frames,
            "warmup": warmup,
            "warmup_frames": warmup_frames,
            "median_ms": round(statistics.median(times), 3),
            "min_ms": round(min(times), 3),
            "max_ms": round(max(times), 3),
            "upload_ms": round(upload_ms, 3),
            "first_frame_ms": round(first_ms, 3),
            "frames_ms": [round(t, 3) for t in times],
        }
        self.unload()
        return result

    def image(self):
        """The last frame, rows top-first, RGB (height x width x 3 uint8)."""
        w, h = self.scene["size"]
        rgba = np.frombuffer(bytes(self.scene["pixels"]), dtype=np.uint8).reshape(h, w, 4)
        return np.ascontiguousarray(rgba[::-1, :, :3])

    def write_png(self, path):
        from PIL import Image

        Path(path).parent.mkdir(parents=True, exist_ok=True)
        Image.fromarray(self.image(), "RGB").save(path)


def serve():
    try:
        peer = Peer()
    except Exception as e:  # noqa: BLE001 - reported to the harness, which says what is missing
        print(json.dumps({"ok": False, "error": f"{type(e).__name__}: {e}"}), flush=True)
        return 2
    print(json.dumps({"ok": True, "info": peer.info}), flush=True)
    for line in sys.stdin:
        if not line.strip():
            continue
        req = json.loads(line)
        if req.get("cmd") == "quit":
            break
        try:
            r = peer.bench(req["header"], req["width"], req["height"], req["frames"], req["warmup"], req.get("camera"), req.get("png"),
                           req.get("warmup_ms", 0))
            print(json.dumps({"ok": True, **r}), flush=True)
        except Exception as e:  # noqa: BLE001
            peer.unload()
            print(json.dumps({"ok": False, "error": f"{type(e).__name__}: {e}"}), flush=True)
    return 0


def main():
    ap = argparse.ArgumentParser(description=__doc__, formatter_class=argparse.RawDescriptionHelpFormatter)
    ap.add_argument("header", nargs="?", help="scenes/NAME.mesh.json")
    ap.add_argument("--serve", action="store_true", help="JSON lines on stdin/stdout (bench/run)")
    ap.add_argument("--size", type=parse_size, default=(512, 512))
    ap.add_argument("--camera", help="camera name (default: the one whose aspect matches --size)")
    ap.add_argument("--frames", type=int, default=20)
    ap.add_argument("--warmup", type=int, default=3)
    ap.add_argument("--warmup-ms", type=float, default=0, help="go on warming up until this many ms have passed")
    ap.add_argument("-o", "--output", help="also write the last frame as a PNG")
    ap.add_argument("--info", action="store_true", help="print the GL strings and exit")
    a = ap.parse_args()
    if a.serve:
        return serve()
    peer = Peer()
    if a.info:
        print(json.dumps(peer.info))
        return 0
    if not a.header:
        ap.error("a scene header (scenes/NAME.mesh.json) is needed")
    r = peer.bench(a.header, a.size[0], a.size[1], a.frames, a.warmup, a.camera, a.output, a.warmup_ms)
    r.pop("frames_ms")
    print(json.dumps(r))
    return 0


if __name__ == "__main__":
    sys.exit(main())
