"""libapriltag 3.3 through ctypes: the families' code books and images (the library's own
`apriltag_to_image`), and its detector, used to check that rendered markers decode with the
right id and corners.

Corner convention (the framework's, docs/architecture.md): TL, TR, BR, BL of the marker seen
upright as the family's image renders it (row 0 at the top), at the outer corners of the
square of `width_at_border` cells; OpenCV pixel coordinates (pixel centres at integers).
libapriltag reports p[0..3] = BL, BR, TR, TL with pixel centres at +0.5.
"""
import ctypes
import ctypes.util

import numpy as np

LIB_PATH = "/usr/lib/x86_64-linux-gnu/libapriltag.so.3"
UTILS_PATH = "/usr/lib/x86_64-linux-gnu/libapriltag-utils.so.3"  # image_u8_destroy lives here

# Families with a square border that the network learns (class index = position here).
FAMILIES = ["tag36h11", "tag25h9", "tag16h5", "tagStandard41h12"]
# Families rendered as unlabelled negatives (distractors). tag36h10 is left out: it has
# tag36h11's exact layout (only the code book differs), so no detector can tell them apart
# by appearance; the code decode rejects it.
NEGATIVE_FAMILIES = ["tagCircle21h7", "tagCircle49h12", "tagCustom48h12", "tagStandard52h13"]


class Family(ctypes.Structure):
    _fields_ = [("ncodes", ctypes.c_uint32), ("codes", ctypes.POINTER(ctypes.c_uint64)),
                ("width_at_border", ctypes.c_int), ("total_width", ctypes.c_int),
                ("reversed_border", ctypes.c_bool), ("nbits", ctypes.c_uint32),
                ("bit_x", ctypes.POINTER(ctypes.c_uint32)), ("bit_y", ctypes.POINTER(ctypes.c_uint32)),
                ("h", ctypes.c_uint32), ("name", ctypes.c_char_p), ("impl", ctypes.c_void_p)]


class ImageU8(ctypes.Structure):
    _fields_ = [("width", ctypes.c_int32), ("height", ctypes.c_int32), ("stride", ctypes.c_int32),
                ("buf", ctypes.POINTER(ctypes.c_uint8))]


class ZArray(ctypes.Structure):
    _fields_ = [("el_sz", ctypes.c_size_t), ("size", ctypes.c_int), ("alloc", ctypes.c_int),
                ("data", ctypes.c_void_p)]


class Detection(ctypes.Structure):
    _fields_ = [("family", ctypes.POINTER(Family)), ("id", ctypes.c_int), ("hamming", ctypes.c_int),
                ("decision_margin", ctypes.c_float), ("H", ctypes.c_void_p),
                ("c", ctypes.c_double * 2), ("p", (ctypes.c_double * 2) * 4)]


class DetectorHead(ctypes.Structure):
    """The leading, user-settable fields of apriltag_detector_t (apriltag.h)."""
    _fields_ = [("nthreads", ctypes.c_int), ("quad_decimate", ctypes.c_float), ("quad_sigma", ctypes.c_float),
                ("refine_edges", ctypes.c_bool), ("decode_sharpening", ctypes.c_double),
                ("debug", ctypes.c_bool)]


_lib = None
_utils = None
_families = {}


def lib():
    global _lib, _utils
    if _lib is None:
        _utils = ctypes.CDLL(UTILS_PATH, mode=ctypes.RTLD_GLOBAL)
        _lib = ctypes.CDLL(LIB_PATH)
        _lib.image_u8_destroy = _utils.image_u8_destroy
        _lib.apriltag_to_image.restype = ctypes.POINTER(ImageU8)
        _lib.apriltag_to_image.argtypes = [ctypes.POINTER(Family), ctypes.c_uint32]
        _lib.image_u8_destroy.argtypes = [ctypes.POINTER(ImageU8)]
        _lib.apriltag_detector_create.restype = ctypes.POINTER(DetectorHead)
        _lib.apriltag_detector_add_family_bits.argtypes = [ctypes.POINTER(DetectorHead), ctypes.POINTER(Family),
                                                           ctypes.c_int]
        _lib.apriltag_detector_detect.restype = ctypes.POINTER(ZArray)
        _lib.apriltag_detector_detect.argtypes = [ctypes.POINTER(DetectorHead), ctypes.POINTER(ImageU8)]
        _lib.apriltag_detections_destroy.argtypes = [ctypes.POINTER(ZArray)]
        _lib.apriltag_detector_destroy.argtypes = [ctypes.POINTER(DetectorHead)]
    return _lib


def family(name):
    """The library's apriltag_family_t for `name` (created once, never destroyed)."""
    if name not in _families:
        fn = getattr(lib(), name + "_create")
        fn.restype = ctypes.POINTER(Family)
        _families[name] = fn()
    return _families[name]


def family_info(name):
    """ncodes, codes (uint64 array), nbits, bit_x, bit_y, width_at_border, total_width,
    reversed_border, h, as plain Python/numpy values."""
    f = family(name).contents
    return dict(name=name, ncodes=f.ncodes, codes=np.array(f.codes[:f.ncodes], np.uint64), nbits=f.nbits,
                bit_x=np.array(f.bit_x[:f.nbits], np.uint32).view(np.int32).astype(np.int64),
                bit_y=np.array(f.bit_y[:f.nbits], np.uint32).view(np.int32).astype(np.int64),
                width_at_border=f.width_at_border, total_width=f.total_width,
                reversed_border=bool(f.reversed_border), h=f.h)


_image_cache = {}


def tag_cells(name, idx):
    """The family's image of tag `idx` (apriltag_to_image): total_width^2 uint8 cells, 0 black,
    255 white, row 0 at the top."""
    key = (name, idx)
    if key not in _image_cache:
        im = lib().apriltag_to_image(family(name), idx)
        w, h, s = im.contents.width, im.contents.height, im.contents.stride
        buf = np.ctypeslib.as_array(im.contents.buf, shape=(h * s,)).reshape(h, s)[:, :w].copy()
        lib().image_u8_destroy(im)
        _image_cache[key] = np.where(buf > 0, 255, 0).astype(np.uint8)
    return _image_cache[key]


def border_square(name):
    """(start, width) in cells of the square whose corners are the marker's corners."""
    f = family(name).contents
    return (f.total_width - f.width_at_border) // 2, f.width_at_border


class Detector:
    """libapriltag's detector for some families; detect(grey) -> list of (family, id, hamming,
    margin, corners[4, 2] in framework order and OpenCV pixels)."""

    def __init__(self, families, decimate=1.0, sigma=0.0, refine_edges=True, nthreads=1, max_hamming=1):
        self.td = lib().apriltag_detector_create()
        for n in families:
            lib().apriltag_detector_add_family_bits(self.td, family(n), max_hamming)
        self.td.contents.quad_decimate = decimate
        self.td.contents.quad_sigma = sigma
        self.td.contents.refine_edges = refine_edges
        self.td.contents.nthreads = nthreads

    def detect(self, grey):
        grey = np.ascontiguousarray(grey, np.uint8)
        h, w = grey.shape
        im = ImageU8(w, h, w, grey.ctypes.data_as(ctypes.POINTER(ctypes.c_uint8)))
        za = lib().apriltag_detector_detect(self.td, ctypes.byref(im))
        out = []
        n = za.contents.size
        ptrs = ctypes.cast(za.contents.data, ctypes.POINTER(ctypes.POINTER(Detection)))
        for i in range(n):
            d = ptrs[i].contents
            p = np.array([[d.p[k][0], d.p[k][1]] for k in range(4)]) - 0.5
            corners = p[[3, 2, 1, 0]]
            out.append((d.family.contents.name.decode(), d.id, d.hamming, d.decision_margin, corners))
        lib().apriltag_detections_destroy(za)
        return out

    def __del__(self):
        try:
            lib().apriltag_detector_destroy(self.td)
        except Exception:
            pass
