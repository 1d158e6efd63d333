#!/usr/bin/env python3
"""Time scikit-image and OpenCV piecewise-affine warps on the data of the Rust warp benchmark.

First run `cargo bench -p exsets-bench --bench warp` (its setup writes target/warp-bench/:
mesh.json with the canonical-frame source vertices, the destination vertices, the triangles and
the blend weights, and texture_NN.png with the 16 premultiplied canonical textures). Then:

    python3 scripts/bench_warp_python.py [--reps N] [--threads T]

Both libraries use pixel centres at integer coordinates; the Rust side puts them at
(x + 0.5, y + 0.5), so 0.5 is subtracted from every vertex here. The 16-texture case blends the
textures first (one tensordot in float32) and warps once, as the Rust synthesizer does.

* OpenCV: per frame, rasterise the destination triangles into a triangle-id image
  (cv2.fillConvexPoly, 8 fractional bits), build the per-pixel source map from each triangle's
  affine map, then cv2.remap (bilinear, transparent border). Same mesh, same triangles.
* scikit-image: per frame, PiecewiseAffineTransform.estimate(dst, src) + skimage.transform.warp
  (order=1). scikit-image triangulates the vertices itself (Delaunay of the destination
  vertices, so its triangles differ from ours and cover the convex hull); the vertex
  correspondence and the images are the same.

Reported: the median wall time per 512 x 512 frame over --reps runs, single-threaded by default,
and how far OpenCV's 16-texture frame (an independent piecewise-affine warp of the same blend)
is from ours (target/warp-bench/exsets_16_textures.png), over the pixels both cover fully.
"""

import argparse
import json
import pathlib
import statistics
import time

import cv2
import numpy as np
import skimage
from skimage.transform import PiecewiseAffineTransform, warp

ROOT = pathlib.Path(__file__).resolve().parent.parent
DATA = ROOT / "target" / "warp-bench"


def load():
    meta = json.loads((DATA / "mesh.json").read_text())
    textures = []
    for i in range(meta["textures"]):
        img = cv2.imread(str(DATA / f"texture_{i:02d}.png"), cv2.IMREAD_UNCHANGED)
        textures.append(cv2.cvtColor(img, cv2.COLOR_BGRA2RGBA))
    src = np.array(meta["src_vertices_frame_px"], dtype=np.float64) - 0.5
    dst = np.array(meta["dst_vertices_px"], dtype=np.float64) - 0.5
    tris = np.array(meta["triangles"], dtype=np.int64)
    weights = np.array(meta["weights"], dtype=np.float32)
    w, h = meta["output_size"]
    return src, dst, tris, weights, np.stack(textures), (h, w)


def affine_dst_to_src(src, dst, tris):
    """Per triangle, the 2 x 3 matrix mapping destination (x, y, 1) to source (x, y)."""
    d = np.concatenate([dst[tris], np.ones((len(tris), 3, 1))], axis=2)  # T x 3 x 3
    s = src[tris]  # T x 3 x 2
    return np.linalg.solve(d, s).transpose(0, 2, 1)  # T x 2 x 3


def opencv_frame(image, src, dst, tris, shape):
    h, w = shape
    label = np.full((h, w), -1, dtype=np.int32)
    fixed = np.round(dst * 256.0).astype(np.int32)
    for t, tri in enumerate(tris):
        cv2.fillConvexPoly(label, fixed[tri], int(t), lineType=cv2.LINE_8, shift=8)
    a = affine_dst_to_src(src, dst, tris).astype(np.float32)
    ys, xs = np.nonzero(label >= 0)
    coef = a[label[ys, xs]]
    map_x = np.full((h, w), -10.0, dtype=np.float32)
    map_y = np.full((h, w), -10.0, dtype=np.float32)
    xf, yf = xs.astype(np.float32), ys.astype(np.float32)
    map_x[ys, xs] = coef[:, 0, 0] * xf + coef[:, 0, 1] * yf + coef[:, 0, 2]
    map_y[ys, xs] = coef[:, 1, 0] * xf + coef[:, 1, 1] * yf + coef[:, 1, 2]
    return cv2.remap(
        image, map_x, map_y, cv2.INTER_LINEAR, borderMode=cv2.BORDER_CONSTANT, borderValue=0
    )


def skimage_frame(image, src, dst, shape):
    # Maps output (destination) coordinates to input (source) coordinates: the inverse map.
    if hasattr(PiecewiseAffineTransform, "from_estimate"):  # scikit-image >= 0.26
        tform = PiecewiseAffineTransform.from_estimate(dst, src)
    else:
        tform = PiecewiseAffineTransform()
        tform.estimate(dst, src)
    return warp(image, tform, output_shape=shape, order=1, mode="constant", cval=0.0,
                preserve_range=True)


def blend(stack, weights):
    return np.tensordot(weights, stack.astype(np.float32), axes=1)


def to_u8(img):
    a = np.clip(img[..., 3:], 0, 255)
    rgb = np.clip(img[..., :3], 0, a)
    return np.concatenate([rgb, a], axis=2).round().astype(np.uint8)


def median_ms(fn, reps):
    fn()  # warm-up
    times = []
    for _ in range(reps):
        t0 = time.perf_counter()
        fn()
        times.append(time.perf_counter() - t0)
    return 1000.0 * statistics.median(times)


def main():
    ap = argparse.ArgumentParser()
    ap.add_argument("--reps", type=int, default=20)
    ap.add_argument("--threads", type=int, default=1, help="OpenCV threads (default 1)")
    args = ap.parse_args()
    cv2.setNumThreads(args.threads)
    src, dst, tris, weights, stack, shape = load()
    one = stack[0]

    results = {
        "opencv_1_texture": median_ms(lambda: opencv_frame(one, src, dst, tris, shape), args.reps),
        "opencv_16_textures": median_ms(
            lambda: to_u8(opencv_frame(blend(stack, weights), src, dst, tris, shape)), args.reps
        ),
        "skimage_1_texture": median_ms(lambda: skimage_frame(one, src, dst, shape), max(3, args.reps // 4)),
        "skimage_16_textures": median_ms(
            lambda: to_u8(skimage_frame(blend(stack, weights), src, dst, shape)),
            max(3, args.reps // 4),
        ),
    }
    print(f"opencv {cv2.__version__} (threads={args.threads}), scikit-image {skimage.__version__}, "
          f"numpy {np.__version__}; {len(tris)} triangles, {len(src)} vertices, output {shape[1]}x{shape[0]}")
    for name, ms in results.items():
        print(f"{name:24s} median {ms:9.2f} ms")
    ours_path = DATA / "exsets_16_textures.png"
    if ours_path.exists():
        ours = cv2.cvtColor(cv2.imread(str(ours_path), cv2.IMREAD_UNCHANGED), cv2.COLOR_BGRA2RGBA)
        theirs = to_u8(opencv_frame(blend(stack, weights), src, dst, tris, shape))
        # Interior pixels: fully covered in ours (our silhouette is antialiased, OpenCV's is not)
        # and opaque in OpenCV's (its bilinear footprint stays inside the texture's silhouette).
        both = (ours[..., 3] == 255) & (theirs[..., 3] == 255)
        diff = np.abs(ours[both].astype(np.int16) - theirs[both].astype(np.int16))[:, :3]
        print(f"ours vs OpenCV, 16 textures: {both.sum()} interior pixels, channel difference "
              f"mean {diff.mean():.3f}, max {diff.max()}, within 1 level {100.0 * (diff <= 1).mean():.2f}%")


if __name__ == "__main__":
    main()
