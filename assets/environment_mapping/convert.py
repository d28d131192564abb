"""How assets/environment_mapping/city.hdr was made (run once, offline; not part of the build).

    npm pack @pmndrs/assets@1.7.0 && tar xzf pmndrs-assets-1.7.0.tgz
    pip install OpenEXR numpy        # OpenEXR 3's binding decodes DWAB, which the `exr` crate does not
    python3 convert.py package/hdri/city.exr.js city.hdr

The package's `hdri/*.exr.js` hold Poly Haven's CC0 HDRIs as base64 OpenEXR
(512x256, DWAB). DWAB is lossy: its ringing leaves a few small negative values,
clamped to 0 here. The result is Radiance RGBE with run-length-encoded scanlines,
which the `image` crate reads.
"""
import base64
import sys

import numpy as np
import OpenEXR

src, dst = sys.argv[1], sys.argv[2]
b64 = open(src).read().split("base64,", 1)[1].split("'", 1)[0]
open("/tmp/panorama.exr", "wb").write(base64.b64decode(b64))
with OpenEXR.File("/tmp/panorama.exr") as f:
    rgb = np.maximum(f.channels()["RGB"].pixels.astype(np.float32), 0.0)
h, w, _ = rgb.shape
m = rgb.max(-1)
mant, e = np.frexp(m)
scale = np.where(m > 1e-32, mant * 256.0 / np.where(m > 1e-32, m, 1), 0)
out = np.zeros((h, w, 4), np.uint8)
out[..., :3] = np.clip(rgb * scale[..., None], 0, 255).astype(np.uint8)
out[..., 3] = np.where(m > 1e-32, e + 128, 0).astype(np.uint8)
with open(dst, "wb") as o:
    o.write(b"#?RADIANCE\n# Poly Haven CC0 HDRI via @pmndrs/assets 1.7.0, converted from DWAB OpenEXR\n")
    o.write(b"FORMAT=32-bit_rle_rgbe\n\n" + f"-Y {h} +X {w}\n".encode())
    for y in range(h):
        o.write(bytes([2, 2, w >> 8, w & 255]))
        for c in range(4):
            row = out[y, :, c].tobytes()
            for i in range(0, w, 128):
                o.write(bytes([len(row[i:i + 128])]) + row[i:i + 128])
