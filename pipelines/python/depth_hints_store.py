"""Read Depth Hints from a depth-hints HDF5 store inside a PyTorch data pipeline.

Needs only h5py and numpy. A HintStore opens its file lazily, in the process that first reads
from it, so one object can be built in a Dataset's __init__ and sent to any number of DataLoader
workers (h5py handles do not pickle and must not cross a fork). Results equal what the reference
trainer gets from the exported .npy files: np.load(path)[0], optionally np.fliplr, then
cv2.resize(..., (W, H), interpolation=cv2.INTER_NEAREST); holes are +0.0.

Speed: the file, its datasets and the image -> row lookup are made once per process; a hint is
one chunk read (into the result's own buffer), the nearest resize and flip as one gather of
precomputed indices, and the depth conversion as a table lookup over the 65,536 int16 values,
computed once with the reference's float32 operations (so the bits are the same).
"""

import os

import h5py
import numpy as np

SUPPORTED_SCHEMA_VERSIONS = (1, 2, 3)  # 2: per-image calibration; 3: optional confidence
_DISPARITY_SCALE = 16  # raw SGBM disparities are fixed point with 4 fractional bits
_STATUS_DONE = 1
_DEPTH_EPSILON = np.float32(1e-7)  # the reference's guard in fx * baseline / (d + 1e-7)


class HintStoreError(LookupError):
    """An image the store does not hold, or a file that is not a readable hint store."""


def nearest_indices(source_size, target_size):
    """Source index of every target index along one axis, as OpenCV's INTER_NEAREST picks it.

    OpenCV 4.6 (imgproc/src/resize.cpp, resizeNN) takes floor(i * (1 / (target / source))) in
    double precision, clamped to source - 1; it is not centre-aligned.
    """
    inverse_scale = 1.0 / (target_size / source_size)
    picked = np.floor(np.arange(target_size, dtype=np.float64) * inverse_scale).astype(np.intp)
    return np.minimum(picked, source_size - 1)


def resize_nearest(image, size):
    """`image` (H x W) at size (height, width) by cv2.resize INTER_NEAREST; a copy if unchanged."""
    height, width = size
    if (height, width) == image.shape:
        return image.copy()
    rows = nearest_indices(image.shape[0], height)
    cols = nearest_indices(image.shape[1], width)
    return image[rows[:, np.newaxis], cols[np.newaxis, :]]


class HintStore:
    """One hint store. Cheap to build and to pickle; the file opens on first use per process.

    Images are named as in split lists: sequence ("2011_09_26/2011_09_26_drive_0001_sync"),
    frame (int) and side ("l" or "r"); a pair of a manifest or layout has its id as sequence
    and frame 0 ("training/000000_10", 0, "l"). `size` is (height, width) of the result; None
    keeps the store's hint resolution. `flip=True` mirrors the hint left-right before resizing,
    as the reference trainer does for flipped samples. `min_confidence` (1..255) makes pixels
    whose `/hints/confidence` is below it "no hint"; only stores with that dataset take it.
    """

    _PER_PROCESS = ("_opened_by", "_file", "_disparity", "_confidence", "_rows", "_camera",
                    "_depth_table", "_gathers")

    def __init__(self, path):
        self.path = os.fspath(path)
        for name in self._PER_PROCESS:
            setattr(self, name, None)

    def __getstate__(self):
        state = self.__dict__.copy()
        for name in self._PER_PROCESS:
            state[name] = None
        return state

    # --- what a trainer calls -------------------------------------------------------------

    def hint(self, sequence, frame, side, size=None, flip=False, min_confidence=None):
        """Hint depth (float32, H x W) in the store's camera units, 0 where there is no hint.

        For KITTI stores these are the reference trainer's 0.1-baseline units, bit for bit the
        values of `depth-hints export`.
        """
        raw = self._resized_raw(sequence, frame, side, size, flip, min_confidence)
        return self._depth_table.take(raw.view(np.uint16))

    def valid_mask(self, sequence, frame, side, size=None, flip=False, min_confidence=None):
        """bool H x W, True where the image has a hint (the trainer's `depth_hint > 0`)."""
        return self._resized_raw(sequence, frame, side, size, flip, min_confidence) > 0

    def disparity(self, sequence, frame, side, size=None, flip=False, min_confidence=None):
        """Hint disparity (float32, H x W) in pixels of the result's width, 0 where none."""
        raw = self._resized_raw(sequence, frame, side, size, flip, min_confidence)
        stored_width = self._disparity.shape[2]
        width = stored_width if size is None else size[1]
        scale = np.float32(width) / np.float32(stored_width)
        disparity = raw.astype(np.float32) / np.float32(_DISPARITY_SCALE) * scale
        return np.where(raw > 0, disparity, np.float32(0.0))

    def metric_depth(self, sequence, frame, side, size=None, flip=False, fx=None, baseline=None,
                     doffs=None, min_confidence=None):
        """Depth in metres (float32, H x W), 0 where there is no hint.

        depth = fx * baseline / (d + doffs), d the hint's disparity in pixels of the source image
        as read from disk. The calibration is the image's in the store (schema 2: from the
        manifest or layout); `fx` (pixels at the source size, e.g. KITTI's P_rect_02[0, 0]),
        `baseline` (metres) and `doffs` (pixels, default 0) override it, and are needed for
        images the store has no calibration for. Depth does not depend on the resize.
        """
        stored = self.calibration(sequence, frame, side)
        if stored is None and (fx is None or baseline is None):
            raise HintStoreError(f"{self.path}: '{sequence} {frame} {side}' has no calibration in "
                                 "the store: give fx and baseline")
        stored_fx, stored_baseline, stored_doffs = stored or (None, None, 0.0)
        fx = stored_fx if fx is None else fx
        baseline = stored_baseline if baseline is None else baseline
        doffs = stored_doffs if doffs is None else doffs
        if not fx > 0 or not baseline > 0:
            raise ValueError(f"fx and baseline must be positive, got {fx} and {baseline}")
        raw = self._resized_raw(sequence, frame, side, size, flip, min_confidence)
        _, source_width = self.source_size(sequence, frame, side)
        to_source = source_width / (_DISPARITY_SCALE * self._disparity.shape[2])
        source_disparity = raw.astype(np.float64) * to_source + doffs
        valid = (raw > 0) & (source_disparity > 0)
        with np.errstate(divide="ignore"):
            depth = np.where(valid, float(fx) * float(baseline) / source_disparity, 0.0)
        return depth.astype(np.float32)

    def confidence(self, sequence, frame, side, size=None, flip=False):
        """uint8 H x W from `/hints/confidence`: 0 no hint, 1..255 higher = more likely right."""
        row = self._row(sequence, frame, side)[0]
        if self._confidence is None:
            raise HintStoreError(f"{self.path}: the store has no /hints/confidence dataset")
        return self._gather(self._read_chunk(self._confidence, row, np.uint8), size, flip)

    def has_confidence(self):
        """True when the store holds `/hints/confidence` (schema 3 stores made to keep it)."""
        self._open()
        return self._confidence is not None

    def calibration(self, sequence, frame, side):
        """(fx, baseline, doffs) of the image's stereo pair as stored, or None without one."""
        return self._row(sequence, frame, side)[2]

    def source_size(self, sequence, frame, side):
        """(height, width) of the image as read from disk, before the resize to the hint size."""
        return self._row(sequence, frame, side)[1]

    def images(self):
        """(sequence, frame, side) of every image that has a hint, in store order."""
        self._open()
        return list(self._rows)

    def __contains__(self, image):
        self._open()
        return tuple(image) in self._rows

    def __len__(self):
        self._open()
        return len(self._rows)

    # --- internals ------------------------------------------------------------------------

    def _resized_raw(self, sequence, frame, side, size, flip, min_confidence):
        """The stored int16 disparity of the image at `size`, flipped, low confidence zeroed."""
        row = self._row(sequence, frame, side)[0]
        raw = self._gather(self._read_chunk(self._disparity, row, np.int16), size, flip)
        if min_confidence is not None:
            if self._confidence is None:
                raise HintStoreError(f"{self.path}: min_confidence needs /hints/confidence, "
                                     "which this store does not have")
            if not 0 <= min_confidence <= 255:
                raise ValueError(f"min_confidence must be in 0..255, got {min_confidence}")
            confidence = self._gather(self._read_chunk(self._confidence, row, np.uint8), size,
                                      flip)
            raw[confidence < min_confidence] = 0
        return raw

    @staticmethod
    def _read_chunk(dataset, row, dtype):
        """Row `row` of an [N, H, W] dataset, read with one HDF5 call into a new array."""
        _, height, width = dataset.shape
        out = np.empty((height, width), dtype=dtype)
        file_space = dataset.id.get_space()
        file_space.select_hyperslab((row, 0, 0), (1, height, width))
        dataset.id.read(h5py.h5s.create_simple((height, width)), file_space, out)
        return out

    def _gather(self, image, size, flip):
        """`image` flipped left-right if asked, then resized as cv2 INTER_NEAREST; `image` itself
        when neither applies (it is a fresh array)."""
        if size is None and not flip:
            return image
        key = (image.shape, None if size is None else tuple(size), bool(flip))
        indices = self._gathers.get(key)
        if indices is None:
            height, width = image.shape if size is None else size
            rows = nearest_indices(image.shape[0], height)
            cols = nearest_indices(image.shape[1], width)
            if flip:
                cols = image.shape[1] - 1 - cols
            indices = (rows[:, np.newaxis] * image.shape[1] + cols[np.newaxis, :]).astype(np.intp)
            self._gathers[key] = indices
        return image.ravel().take(indices)

    def _open(self):
        if self._file is not None and self._opened_by == os.getpid():
            return
        try:
            handle = h5py.File(self.path, "r")
        except OSError as error:
            raise HintStoreError(f"{self.path}: cannot open the hint store: {error}") from None
        attributes = handle.attrs
        version = attributes.get("schema_version")
        if version is None:
            raise HintStoreError(f"{self.path}: not a hint store: no 'schema_version' attribute")
        if int(version) not in SUPPORTED_SCHEMA_VERSIONS:
            raise HintStoreError(f"{self.path}: unsupported hint store schema_version {version} "
                                 f"(this reader knows {SUPPORTED_SCHEMA_VERSIONS})")
        if int(attributes["disparity_scale"]) != _DISPARITY_SCALE:
            raise HintStoreError(f"{self.path}: bad hint store: disparity_scale is "
                                 f"{attributes['disparity_scale']}, expected {_DISPARITY_SCALE}")
        index = handle["index"]
        sequences = index["sequence"].asstr()[()]
        frames = index["frame"][()]
        sides = index["side"][()]
        statuses = index["status"][()]
        source_heights = index["source_height"][()]
        source_widths = index["source_width"][()]
        calibrations = [index[name][()] if name in index else np.full(len(statuses), np.nan)
                        for name in ("fx", "baseline", "doffs")]
        rows = {}
        for row in np.flatnonzero(statuses == _STATUS_DONE).tolist():
            image = (sequences[row], int(frames[row]), sides[row].decode())
            calibration = tuple(float(column[row]) for column in calibrations)
            rows.setdefault(image, (row, (int(source_heights[row]), int(source_widths[row])),
                                    None if np.isnan(calibration[0]) else calibration))
        hints = handle["hints"]
        disparity = hints["disparity"]
        confidence = hints["confidence"] if "confidence" in hints else None
        if confidence is not None and confidence.shape != disparity.shape:
            raise HintStoreError(f"{self.path}: bad hint store: /hints/confidence has shape "
                                 f"{confidence.shape}, /hints/disparity {disparity.shape}")
        fx, baseline = np.float32(attributes["fx"]), np.float32(attributes["baseline"])
        self._file = handle
        self._disparity = disparity
        self._confidence = confidence
        self._rows = rows
        self._camera = (fx, baseline)
        self._depth_table = _depth_table(fx, baseline)
        self._gathers = {}
        self._opened_by = os.getpid()

    def _row(self, sequence, frame, side):
        self._open()
        try:
            return self._rows[(sequence, int(frame), side)]
        except KeyError:
            raise HintStoreError(f"{self.path}: no hint for '{sequence} {frame} {side}' "
                                 "(not in the store, or its hint failed)") from None


def _depth_table(fx, baseline):
    """Depth of every int16 raw disparity, indexed by its uint16 bit pattern: the reference's
    float32 fx * baseline / (raw / 16 + 1e-7) for raw > 0, +0.0 otherwise."""
    raw = np.arange(1 << 16, dtype=np.uint16).view(np.int16)
    disparity = raw.astype(np.float32) / np.float32(_DISPARITY_SCALE)
    with np.errstate(divide="ignore", invalid="ignore"):
        depth = (fx * baseline) / (disparity + _DEPTH_EPSILON)
    return np.where(raw > 0, depth, np.float32(0.0)).astype(np.float32)
