#!/usr/bin/python3
"""Independent reference for `adit esdt`: reads the same input file with its own parsers,
computes the signed EDT with scipy.ndimage.distance_transform_edt, and compares it with
adit's output .npy.

usage: esdt_reference.py IN ADIT_OUT.npy [--resolution R] [--threshold T]
                         [--unknown-occupied] [--occupied ADIT_OCCUPIED.npy]

IN is .npy (uint8), map_server .yaml (PGM, or PNG through PIL), Moving AI .map or .3dmap.
Resolution: --resolution, else the YAML's, else 1.0 (as adit esdt).
Signed EDT: free voxel -> + distance to the nearest occupied voxel centre, occupied voxel
-> - distance to the nearest free voxel centre, in metres; no occupied voxel -> +inf
everywhere, no free voxel -> -inf.

Prints, one per line:
  OCCUPANCY match|mismatch ...   (only with --occupied: adit's thresholded grid vs ours)
  RESULT pass|fail|skip ...      (the ESDT comparison, or why it was skipped)
Exit code: 0 pass, 1 fail, 77 skip, 2 bad usage or input.
Tolerance: |adit - ref| <= 1e-4 * resolution + 2.4e-7 * |ref| (the second term is float32
rounding of large distances, 2 ulp).
"""
import argparse
import os
import sys


def skip(reason):
    print("RESULT skip " + reason)
    sys.exit(77)


def bad(reason):
    print("RESULT fail input: " + reason)
    sys.exit(2)


try:
    import numpy as np
    from scipy import ndimage
except ImportError as e:  # pragma: no cover
    skip("numpy/scipy not importable with %s: %s" % (sys.executable, e))


def read_pgm(path):
    with open(path, "rb") as f:
        data = f.read()
    if data[:2] != b"P5":
        bad("%s: not a binary PGM" % path)
    pos = 2
    tokens = []
    while len(tokens) < 3:
        while pos < len(data) and (data[pos:pos + 1].isspace() or data[pos:pos + 1] == b"#"):
            if data[pos:pos + 1] == b"#":
                while pos < len(data) and data[pos:pos + 1] not in (b"\n", b"\r"):
                    pos += 1
            else:
                pos += 1
        start = pos
        while pos < len(data) and data[pos:pos + 1].isdigit():
            pos += 1
        tokens.append(int(data[start:pos]))
    width, height, maxval = tokens
    if maxval != 255:
        bad("%s: maxval %d" % (path, maxval))
    pos += 1  # exactly one whitespace byte
    raster = np.frombuffer(data, dtype=np.uint8, count=width * height, offset=pos)
    # (sum of R, G, B; alpha or None): grey counts three times, as map_server's channel average.
    return 3.0 * raster.reshape(height, width).astype(np.float64), None


def read_png(path):
    """(sum of R, G, B as float; alpha or None), values as stored (no gamma)."""
    try:
        from PIL import Image
    except ImportError:
        skip("PIL (python3-pil) is not importable; PNG map %s not checked" % path)
    img = Image.open(path)
    img.load()
    if img.mode in ("L", "1", "I;16", "I"):
        arr = np.asarray(img)
        if img.mode == "1":
            arr = arr.astype(np.int64) * 255
        elif arr.dtype != np.uint8:
            arr = arr.astype(np.int64) >> 8
        return 3.0 * arr.astype(np.float64), None
    if img.mode in ("RGBA", "LA", "PA") or "transparency" in img.info:
        rgba = np.asarray(img.convert("RGBA")).astype(np.float64)
        return rgba[:, :, :3].sum(axis=2), rgba[:, :, 3]
    return np.asarray(img.convert("RGB")).astype(np.float64).sum(axis=2), None


def parse_yaml(path):
    try:
        import yaml
        with open(path) as f:
            doc = yaml.safe_load(f)
    except ImportError:
        doc = {}
        with open(path) as f:
            for line in f:
                line = line.split("#", 1)[0].strip()
                if not line:
                    continue
                key, value = [s.strip() for s in line.split(":", 1)]
                value = value.strip("'\"")
                if value.startswith("["):
                    value = [float(v) for v in value.strip("[]").split(",")]
                doc[key] = value
    return doc


def load_map_server(path):
    doc = parse_yaml(path)
    image = os.path.join(os.path.dirname(path), str(doc["image"]))
    with open(image, "rb") as f:
        signature = f.read(8)
    rgb_sum, alpha = read_png(image) if signature.startswith(b"\x89PNG") else read_pgm(image)
    negate = int(doc["negate"])
    occ_t = float(doc["occupied_thresh"])
    free_t = float(doc["free_thresh"])
    mode = str(doc.get("mode", "trinary"))
    # nav2 map_io: the channel average; trinary mode averages alpha in when there is one.
    if mode == "trinary" and alpha is not None:
        value = (rgb_sum + alpha) / 4.0
    else:
        value = rgb_sum / 3.0
    p = value / 255.0 if negate else (255.0 - value) / 255.0
    out = np.full(value.shape, 255, dtype=np.uint8)
    if mode == "raw":
        out = np.rint(value).astype(np.uint8)
    else:
        if mode == "scale":
            mid = np.rint(99.0 * (p - free_t) / (occ_t - free_t))
            between = (p <= occ_t) & (p >= free_t)
            out[between] = mid[between].astype(np.uint8)
        out[p > occ_t] = 100
        out[p < free_t] = 0
        if mode == "scale" and alpha is not None:
            out[alpha < 255] = 255
    # Grid y grows upward: grid row j is image row H - 1 - j.
    return out[::-1].copy(), float(doc["resolution"])


def load_movingai_map(path):
    with open(path) as f:
        lines = [l.rstrip("\r\n") for l in f]
    header = {}
    i = 0
    while lines[i].strip() != "map":
        key, value = lines[i].split()
        header[key] = value
        i += 1
    h, w = int(header["height"]), int(header["width"])
    rows = lines[i + 1:i + 1 + h]
    grid = np.zeros((h, w), dtype=np.uint8)
    for y, row in enumerate(rows):
        row = row.rstrip("\r")
        if len(row) < w:
            bad("%s: short row %d" % (path, y))
        for x, c in enumerate(row[:w]):
            if c in ".GS":
                grid[y, x] = 0
            elif c in "@OTW":
                grid[y, x] = 100
            else:
                bad("%s: unknown terrain %r at (%d, %d)" % (path, c, x, y))
    return grid


def load_movingai_3dmap(path):
    with open(path) as f:
        header = f.readline().split()
        if header[0] != "voxel":
            bad("%s: no 'voxel X Y Z' header" % path)
        nx, ny, nz = int(header[1]), int(header[2]), int(header[3])
        xyz = np.loadtxt(f, dtype=np.int64, ndmin=2)
    grid = np.zeros((nz, ny, nx), dtype=np.uint8)
    if xyz.size:
        grid[xyz[:, 2], xyz[:, 1], xyz[:, 0]] = 100
    return grid


def signed_edt(occupied, resolution):
    free = ~occupied
    if not occupied.any():
        return np.full(occupied.shape, np.inf)
    if not free.any():
        return np.full(occupied.shape, -np.inf)
    pos = ndimage.distance_transform_edt(free, sampling=resolution)
    neg = ndimage.distance_transform_edt(occupied, sampling=resolution)
    return np.where(free, pos, -neg)


def main():
    ap = argparse.ArgumentParser()
    ap.add_argument("input")
    ap.add_argument("adit_out")
    ap.add_argument("--resolution", type=float)
    ap.add_argument("--threshold", type=int, default=70)
    ap.add_argument("--unknown-occupied", action="store_true")
    ap.add_argument("--occupied", help="adit's --dump-occupied output to compare with ours")
    args = ap.parse_args()

    resolution = 1.0
    path = args.input
    if path.endswith(".npy"):
        occ = np.load(path)
        if occ.dtype != np.uint8:
            bad("%s: dtype %s" % (path, occ.dtype))
    elif path.endswith(".yaml") or path.endswith(".yml"):
        occ, resolution = load_map_server(path)
    elif path.endswith(".3dmap"):
        occ = load_movingai_3dmap(path)
    elif path.endswith(".map"):
        occ = load_movingai_map(path)
    else:
        bad("unknown input type " + path)
    if args.resolution is not None:
        resolution = args.resolution

    bad_values = (occ > 100) & (occ != 255)
    if bad_values.any():
        bad("%s: %d values outside 0..100/255" % (path, int(bad_values.sum())))
    occupied = (occ > args.threshold) & (occ != 255)
    if args.unknown_occupied:
        occupied |= occ == 255

    if args.occupied:
        theirs = np.load(args.occupied)
        if theirs.shape != occupied.shape:
            print("OCCUPANCY mismatch shape adit=%s ref=%s" % (theirs.shape, occupied.shape))
        else:
            diff = (theirs != 0) != occupied
            n = int(diff.sum())
            if n == 0:
                print("OCCUPANCY match voxels=%d occupied=%d" % (occupied.size, int(occupied.sum())))
            else:
                first = tuple(int(v) for v in np.argwhere(diff)[0])
                print("OCCUPANCY mismatch count=%d first=%s" % (n, first))

    ref = signed_edt(occupied, resolution)
    out = np.load(args.adit_out)
    if out.dtype != np.float32:
        print("RESULT fail dtype %s is not float32" % out.dtype)
        return 1
    if out.shape != ref.shape:
        print("RESULT fail shape adit=%s ref=%s" % (out.shape, ref.shape))
        return 1
    if np.isnan(out).any():
        print("RESULT fail %d NaN values" % int(np.isnan(out).sum()))
        return 1
    inf_ref = np.isinf(ref)
    inf_mismatch = (np.isinf(out) != inf_ref) | (inf_ref & (np.sign(out) != np.sign(ref)))
    if inf_mismatch.any():
        first = tuple(int(v) for v in np.argwhere(inf_mismatch)[0])
        print("RESULT fail infinity mismatch count=%d first=%s" % (int(inf_mismatch.sum()), first))
        return 1
    finite = ~inf_ref
    err = np.abs(out.astype(np.float64) - ref)
    err[~finite] = 0.0
    tol = 1e-4 * resolution + 2.4e-7 * np.abs(np.where(finite, ref, 0.0))
    over = err > tol
    max_err = float(err.max()) if err.size else 0.0
    shape = "x".join(str(s) for s in ref.shape)
    if over.any():
        first = tuple(int(v) for v in np.argwhere(over)[0])
        print("RESULT fail max_abs_error=%.6g resolution=%g shape=%s over_tolerance=%d first=%s adit=%r ref=%r"
              % (max_err, resolution, shape, int(over.sum()), first, float(out[first]), float(ref[first])))
        return 1
    print("RESULT pass max_abs_error=%.6g resolution=%g shape=%s occupied=%d" %
          (max_err, resolution, shape, int(occupied.sum())))
    return 0


if __name__ == "__main__":
    sys.exit(main())
