"""Read Depth Hints from a depth-hints HDF5 store inside a PyTorch data pipeline.

Needs only h5py and numpy. A HintStore opens its file lazily, in the process that first reads
from it, so one object can be built in a Dataset's __init__ and sent to any number of DataLoader
workers (h5py handles do not pickle and must not cross a fork). Results equal what the reference
trainer gets from the exported .npy files: np.load(path)[0], optionally np.fliplr, then
cv2.resize(..., (W, H), interpolation=cv2.INTER_NEAREST); holes are 0 with the reference's sign.

Speed: the file, its datasets and the image -> row lookup are made once per process; a hint is
one chunk read (into the result's own buffer), the nearest resize and flip as one gather of
precomputed indices, and the depth conversion as a table lookup over the 65,536 int16 values,
computed once with the reference's float32 operations (so the bits are the same).
"""

import hashlib
import os

import h5py
import numpy as np

# 2: per-image calibration; 3: optional confidence; 4: sealed (attributes_sha256, Fletcher-32)
SUPPORTED_SCHEMA_VERSIONS = (1, 2, 3, 4)
MAX_STORE_ROWS = 1_000_000  # as the C++ reader (kMaxStoreRows): the most rows a store may have
# As the C++ reader (WithinImageLimits): the largest hint size
_MAX_SIDE, _MAX_PIXELS = 20_000, 50_000_000
_DISPARITY_SCALE = 16  # raw SGBM disparities are fixed point with 4 fractional bits
_STATUS_DONE = 1
_DEPTH_EPSILON = np.float32(1e-7)  # the reference's guard in fx * baseline / (d + 1e-7)
_DIGEST = "attributes_sha256"
_TEXT_DIGEST = "text_sha256"  # attribute of /index/sequence
_STORAGE_DIGEST = "text_storage_sha256"  # attribute of /index/sequence
# The reference camera every store has, as factors of the hint width or height (or a constant).
_CAMERA = (("fx", 0.58, 2), ("fy", 1.92, 1), ("cx", 0.5, 2), ("cy", 0.5, 1), ("baseline", 0.1, 0))
_INDEX_DTYPES = {"frame": "<i4", "source_width": "<i4", "source_height": "<i4",
                 "coverage": "<f4", "status": "|i1", "fx": "<f4", "baseline": "<f4",
                 "doffs": "<f4"}
_INDEX_TEXT = ("sequence", "error", "image_path")
_OPTIONAL_INDEX = ("fx", "baseline", "doffs", "image_path")  # absent from older schemas


class HintStoreError(LookupError):
    """An image the store does not hold, or a file that is not a readable hint store."""


def canonical_attributes(handle):
    """The canonical bytes of every root attribute but attributes_sha256 (docs/store-format.md,
    "Integrity"): per attribute in name order, name NUL tag NUL dims NUL length NUL value."""
    parts = []
    for name in sorted(handle.attrs.keys()):
        if name == _DIGEST:
            continue
        attribute = h5py.h5a.open(handle.id, name.encode())
        dtype, shape = attribute.dtype, attribute.shape
        string = h5py.check_string_dtype(dtype)
        if string is not None and string.length is None and shape == ():
            tag, value = "str", handle.attrs[name]
            value = value.encode("utf-8") if isinstance(value, str) else bytes(value)
        elif string is None and dtype.kind in "iuf":
            tag = f"{dtype.kind}{dtype.itemsize}"
            value = np.asarray(handle.attrs[name], dtype=dtype.newbyteorder("<")).tobytes()
        else:
            raise HintStoreError(f"{handle.filename}: bad hint store: attribute '{name}' has a "
                                 "type hint stores do not use")
        dims = ",".join(str(extent) for extent in shape)
        parts.append(b"\0".join([name.encode(), tag.encode(), dims.encode(),
                                  str(len(value)).encode(), value]))
    return b"".join(parts)


def attributes_digest(handle):
    """The hex SHA-256 a sealed store keeps in its root attribute attributes_sha256."""
    return hashlib.sha256(canonical_attributes(handle)).hexdigest()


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

    def _read_chunk(self, dataset, row, dtype):
        """Row `row` of an [N, H, W] dataset, read with one HDF5 call into a new array; a done
        row without a stored chunk (which HDF5 would read as the fill value) is damage."""
        if dataset.id.get_chunk_info_by_coord((row, 0, 0)).byte_offset is None:
            raise HintStoreError(f"{self.path}: damaged store: row {row} is marked done, but "
                                 f"{dataset.name} has no chunk for it (`depth-hints verify` "
                                 "lists all such damage)")
        _, height, width = dataset.shape
        out = np.empty((height, width), dtype=dtype)
        file_space = dataset.id.get_space()
        file_space.select_hyperslab((row, 0, 0), (1, height, width))
        try:
            dataset.id.read(h5py.h5s.create_simple((height, width)), file_space, out)
        except OSError as error:  # a chunk whose checksum or compressed stream is damaged
            raise HintStoreError(f"{self.path}: damaged store: row {row} of {dataset.name} cannot "
                                 f"be read: {error}") from None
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
        try:
            self._load(handle)
        except OSError as error:  # HDF5 failed: a checksum, a compressed stream, a bad link
            handle.close()
            raise HintStoreError(f"{self.path}: damaged store: {error}") from None
        except BaseException:
            handle.close()
            raise

    def _load(self, handle):
        """Checks the open store and loads its index (see _checked_groups)."""
        hints, index = _checked_groups(self.path, handle)
        attributes = handle.attrs
        sealed = int(attributes["schema_version"]) >= 4
        _check_index_storage(self.path, index, sealed)  # before h5py follows a string reference
        sequences = index["sequence"].asstr()[()]
        _check_index_text(self.path, index, sequences, sealed)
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
            calibrated = not all(np.isnan(value) for value in calibration)
            if calibrated and not (calibration[0] > 0 and calibration[1] > 0
                                   and np.isfinite(calibration).all()):
                raise HintStoreError(f"{self.path}: bad hint store: row {row} has a calibration "
                                     f"that cannot be used (fx, baseline, doffs {calibration})")
            rows.setdefault(image, (row, (int(source_heights[row]), int(source_widths[row])),
                                    calibration if calibrated else None))
        disparity = hints["disparity"]
        confidence = hints["confidence"] if "confidence" in hints else None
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


def _hard_link(path, group, name):
    """Fails unless `group`/`name` is a hard link of the file holding its own data."""
    link = group.get(name, getlink=True)
    if link is None:
        raise HintStoreError(f"{path}: not a hint store: it has no {group.name.rstrip('/')}/{name}")
    if not isinstance(link, h5py.HardLink):
        kind = "a soft" if isinstance(link, h5py.SoftLink) else "an external"
        raise HintStoreError(f"{path}: not a hint store: {group.name.rstrip('/')}/{name} is {kind} "
                             "link, not an object of the file itself")
    target = group[name]
    if isinstance(target, h5py.Dataset) and (target.is_virtual or target.external):
        raise HintStoreError(f"{path}: not a hint store: dataset {target.name} keeps its data in "
                             "other files")
    return target


def _index_digest(path, index, name, sealed):
    """The digest attribute `name` of /index/sequence; None when a store before schema 4 (not
    `sealed`) has none."""
    stored = index["sequence"].attrs.get(name)
    if stored is None and sealed:
        raise HintStoreError(f"{path}: damaged store: /index/sequence has lost its attribute "
                             f"'{name}'")
    return stored


def _check_index_storage(path, index, sealed):
    """The stored references of the string columns against the text_storage_sha256 of
    /index/sequence (the C++ reader's CheckIndexStorage): HDF5 follows them unchecked."""
    stored = _index_digest(path, index, _STORAGE_DIGEST, sealed)
    if stored is None:
        return
    digest = hashlib.sha256()
    with open(path, "rb") as file:
        for name in ("sequence", "error", "image_path"):
            if name not in index:
                continue
            offset = index[name].id.get_offset()
            if offset is None:
                digest = None
                break
            file.seek(offset)
            digest.update(file.read(index[name].id.get_storage_size()))
    if digest is None or stored != digest.hexdigest():
        raise HintStoreError(f"{path}: damaged store: the string columns of /index are not stored "
                             f"as they were written (their SHA-256 '{_STORAGE_DIGEST}' differs: "
                             "the file is damaged, or was rewritten by a tool such as h5repack)")


def _check_index_text(path, index, sequences, sealed):
    """The sequences and image paths against the text_sha256 of /index/sequence (the C++
    reader's CheckIndexText); a sealed store (schema 4) must have it."""
    stored = _index_digest(path, index, _TEXT_DIGEST, sealed)
    if stored is None:
        return
    texts = list(sequences)
    if "image_path" in index:
        texts += list(index["image_path"].asstr()[()])
    digest = hashlib.sha256(b"".join(text.encode("utf-8") + b"\0" for text in texts))
    if stored != digest.hexdigest():
        raise HintStoreError(f"{path}: damaged store: the sequences or image paths of /index do "
                             f"not match their SHA-256 '{_TEXT_DIGEST}'")


def _checked_groups(path, handle):
    """/hints and /index of an open store after the checks the C++ reader makes (store_open.h):
    schema and constants, the reference camera, the attribute digest (from schema 4), links,
    exact dtypes, shapes, chunks and the row cap."""
    attributes = handle.attrs
    version = attributes.get("schema_version")
    if version is None:
        raise HintStoreError(f"{path}: not a hint store: no 'schema_version' attribute")
    if int(version) not in SUPPORTED_SCHEMA_VERSIONS:
        raise HintStoreError(f"{path}: unsupported hint store schema_version {version} "
                             f"(this reader knows {SUPPORTED_SCHEMA_VERSIONS})")
    if int(attributes["disparity_scale"]) != _DISPARITY_SCALE:
        raise HintStoreError(f"{path}: bad hint store: disparity_scale is "
                             f"{attributes['disparity_scale']}, expected {_DISPARITY_SCALE}")
    width, height = int(attributes["width"]), int(attributes["height"])
    if not (0 < width <= _MAX_SIDE and 0 < height <= _MAX_SIDE
            and width * height <= _MAX_PIXELS):
        raise HintStoreError(f"{path}: bad hint store: its hint size {width}x{height} is beyond "
                             "any image this tool makes")
    for name, factor, axis in _CAMERA:
        stored = attributes[name]
        scale = {2: width, 1: height, 0: 1}[axis]
        expected = np.float32(np.float32(factor) * np.float32(scale))
        if not abs(float(stored) - float(expected)) <= 1e-6 * float(expected):
            raise HintStoreError(f"{path}: bad hint store: its camera {name} is {stored}, but a "
                                 f"store of {width}x{height} hints has {expected}")
    if _DIGEST in attributes:
        if attributes[_DIGEST] != attributes_digest(handle):
            raise HintStoreError(f"{path}: damaged store: its root attributes do not match their "
                                 f"SHA-256 '{_DIGEST}'")
    elif int(version) >= 4:
        raise HintStoreError(f"{path}: damaged store: its root attribute '{_DIGEST}' is missing")
    hints = _hard_link(path, handle, "hints")
    index = _hard_link(path, handle, "index")
    names = ["disparity", "setting"] + (["confidence"] if "confidence" in hints else [])
    rows = None
    for name in names:
        dataset = _hard_link(path, hints, name)
        dtype = "<i2" if name == "disparity" else "|u1"
        if (dataset.dtype.str != dtype or len(dataset.shape) != 3
                or dataset.shape[1:] != (height, width) or dataset.chunks != (1, height, width)):
            raise HintStoreError(f"{path}: not a hint store: /hints/{name} must be "
                                 f"[N,{height},{width}] of {np.dtype(dtype).name} in chunks of one "
                                 f"image, not {dataset.shape} of {dataset.dtype}")
        if rows is not None and dataset.shape[0] != rows:
            raise HintStoreError(f"{path}: bad hint store: the /hints datasets differ in rows")
        rows = dataset.shape[0]
    if rows == 0:
        raise HintStoreError(f"{path}: bad hint store: it holds no images")
    if rows > MAX_STORE_ROWS:
        raise HintStoreError(f"{path}: bad hint store: /hints/disparity declares {rows} entries, "
                             f"more than the {MAX_STORE_ROWS} rows a store may have")
    for name in ("sequence", "frame", "side", "source_width", "source_height", "coverage",
                 "status", "error", "fx", "baseline", "doffs", "image_path"):
        if name in _OPTIONAL_INDEX and name not in index:
            continue
        column = _hard_link(path, index, name)
        if name in _INDEX_TEXT:
            string = h5py.check_string_dtype(column.dtype)
            fits = string is not None and string.length is None
        elif name == "side":
            string = h5py.check_string_dtype(column.dtype)
            fits = string is not None and string.length == 1
        else:
            fits = column.dtype.str == _INDEX_DTYPES[name]
        if not fits or column.shape != (rows,):
            raise HintStoreError(f"{path}: bad hint store: /index/{name} is {column.shape} of "
                                 f"{column.dtype}, not the schema's {rows} entries of its type")
    return hints, index


def _depth_table(fx, baseline):
    """Depth of every int16 raw disparity, indexed by its uint16 bit pattern: the reference's
    float32 fx * baseline / (raw / 16 + 1e-7) for raw > 0; where there is no hint 0 with the
    sign the reference writes: +0.0 for -1 (the winning setting found disparity 0), else -0.0."""
    raw = np.arange(1 << 16, dtype=np.uint16).view(np.int16)
    disparity = raw.astype(np.float32) / np.float32(_DISPARITY_SCALE)
    with np.errstate(divide="ignore", invalid="ignore"):
        depth = (fx * baseline) / (disparity + _DEPTH_EPSILON)
    hole = np.where(raw == -1, np.float32(0.0), np.float32(-0.0))
    return np.where(raw > 0, depth, hole).astype(np.float32)
