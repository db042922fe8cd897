"""depth_hints_store on small stores written here with h5py: schema 3's optional
/hints/confidence and min_confidence, the depth table against the element-wise formula on every
int16 value, and the flip/resize gather against numpy's own flip and index arithmetic.
  reader_confidence_test.py   (needs no other file)
"""

import hashlib
import os
import tempfile
import unittest

import h5py
import numpy as np

import depth_hints_store

HEIGHT, WIDTH = 256, 256  # 65,536 pixels: every int16 value once


def write_store(path, disparity, confidence=None, schema_version=3, failed_rows=()):
    """A store of every dataset and attribute the reader checks, as a schema `schema_version`
    store without digests (schema 4 stores get them: attributes_digest)."""
    count, height, width = disparity.shape
    with h5py.File(path, "w") as file:
        file.attrs["schema_version"] = np.int32(schema_version)
        file.attrs["disparity_scale"] = np.int32(16)
        file.attrs["width"], file.attrs["height"] = np.int32(width), np.int32(height)
        # The reference camera, in float32 as the C++ writer computes it.
        for name, factor, extent in (("fx", 0.58, width), ("fy", 1.92, height),
                                     ("cx", 0.5, width), ("cy", 0.5, height), ("baseline", 0.1, 1)):
            file.attrs[name] = np.float32(np.float32(factor) * np.float32(extent))
        chunks = (1,) + disparity.shape[1:]
        file.create_dataset("hints/disparity", data=disparity, chunks=chunks, shuffle=True,
                            compression="gzip", compression_opts=4)
        setting = np.where(disparity > 0, 1, 255).astype(np.uint8)
        file.create_dataset("hints/setting", data=setting, chunks=chunks, shuffle=True,
                            compression="gzip", compression_opts=4)
        if confidence is not None:
            file.create_dataset("hints/confidence", data=confidence, chunks=chunks, shuffle=True,
                                compression="gzip", compression_opts=4)
            file.attrs["confidence_scale"] = "test: 255 = sure"
        index = file.create_group("index")
        index["sequence"] = np.array([f"seq/{row}" for row in range(count)],
                                     dtype=h5py.string_dtype())
        index["frame"] = np.arange(count, dtype=np.int32)
        index["side"] = np.array([b"l"] * count, dtype="S1")
        status = np.ones(count, np.int8)
        status[list(failed_rows)] = 2
        index["status"] = status
        index["source_height"] = np.full(count, 375, np.int32)
        index["source_width"] = np.full(count, 1242, np.int32)
        index["coverage"] = np.full(count, 0.5, np.float32)
        index["error"] = np.array([""] * count, dtype=h5py.string_dtype())
    if schema_version >= 4:
        seal(path)


def seal(path):
    """The digests of a schema 4 store (docs/store-format.md, "Integrity"), made here from their
    definition rather than by the package under test."""
    with h5py.File(path, "r+") as file:
        index = file["index"]
        texts = [t.encode() + b"\0" for t in index["sequence"].asstr()[()]]
        index["sequence"].attrs["text_sha256"] = hashlib.sha256(b"".join(texts)).hexdigest()
    stored = b""
    with h5py.File(path, "r") as file, open(path, "rb") as raw:
        for name in ("sequence", "error"):
            raw.seek(file["index"][name].id.get_offset())
            stored += raw.read(file["index"][name].id.get_storage_size())
    with h5py.File(path, "r+") as file:
        file["index/sequence"].attrs["text_storage_sha256"] = hashlib.sha256(stored).hexdigest()
        file.attrs["attributes_sha256"] = depth_hints_store.attributes_digest(file)


def every_int16_value(seed):
    values = np.arange(1 << 16, dtype=np.uint16).view(np.int16)
    return np.random.default_rng(seed).permutation(values).reshape(HEIGHT, WIDTH)


class ReaderOnHandMadeStores(unittest.TestCase):
    def setUp(self):
        self.folder = tempfile.TemporaryDirectory()
        self.path = os.path.join(self.folder.name, "store.h5")
        self.disparity = np.stack([every_int16_value(1), every_int16_value(2)])
        rng = np.random.default_rng(3)
        self.confidence = rng.integers(1, 256, self.disparity.shape).astype(np.uint8)
        self.confidence[self.disparity <= 0] = 0
        write_store(self.path, self.disparity, self.confidence)

    def tearDown(self):
        self.folder.cleanup()

    def test_depth_equals_the_elementwise_formula_on_every_int16_value(self):
        store = depth_hints_store.HintStore(self.path)
        raw = self.disparity[0]
        fx, baseline = np.float32(0.58 * WIDTH), np.float32(0.1)
        with np.errstate(divide="ignore", invalid="ignore"):
            expected = (fx * baseline) / (raw.astype(np.float32) / np.float32(16)
                                          + np.float32(1e-7))
        # No hint: the reference's zero, +0.0 for -1 (the winner found disparity 0), else -0.0.
        hole = np.where(raw == -1, np.float32(0.0), np.float32(-0.0))
        expected = np.where(raw > 0, expected, hole).astype(np.float32)
        hint = store.hint("seq/0", 0, "l")
        self.assertEqual(hint.dtype, np.float32)
        self.assertEqual(hint.tobytes(), expected.tobytes())
        self.assertTrue(np.array_equal(np.signbit(hint), (raw <= 0) & (raw != -1)))

    def test_flip_and_resize_equal_fliplr_then_nearest_indices(self):
        store = depth_hints_store.HintStore(self.path)
        full = store.hint("seq/1", 1, "l")
        for size in [(96, 320), (256, 256), (300, 700), (1, 1)]:
            for flip in (False, True):
                with self.subTest(size=size, flip=flip):
                    source = np.fliplr(full) if flip else full
                    rows = depth_hints_store.nearest_indices(HEIGHT, size[0])
                    cols = depth_hints_store.nearest_indices(WIDTH, size[1])
                    expected = source[rows[:, np.newaxis], cols[np.newaxis, :]]
                    got = store.hint("seq/1", 1, "l", size=size, flip=flip)
                    self.assertEqual(got.tobytes(), expected.tobytes())
                    mask = store.valid_mask("seq/1", 1, "l", size=size, flip=flip)
                    np.testing.assert_array_equal(mask, expected > 0)

    def test_min_confidence_turns_low_confidence_pixels_into_no_hint(self):
        store = depth_hints_store.HintStore(self.path)
        self.assertTrue(store.has_confidence())
        np.testing.assert_array_equal(store.confidence("seq/0", 0, "l"), self.confidence[0])
        plain = store.hint("seq/0", 0, "l")
        for threshold in (1, 100, 200, 255):
            with self.subTest(threshold=threshold):
                kept = self.confidence[0] >= threshold
                hint = store.hint("seq/0", 0, "l", min_confidence=threshold)
                np.testing.assert_array_equal(hint, np.where(kept, plain, np.float32(0.0)))
                mask = store.valid_mask("seq/0", 0, "l", min_confidence=threshold)
                np.testing.assert_array_equal(mask, kept & (self.disparity[0] > 0))
                disparity = store.disparity("seq/0", 0, "l", min_confidence=threshold)
                np.testing.assert_array_equal(disparity > 0, mask)
                metric = store.metric_depth("seq/0", 0, "l", fx=700.0, baseline=0.5,
                                            min_confidence=threshold)
                np.testing.assert_array_equal(metric > 0, mask)
        # 200 removes about 200/255 of the hinted pixels, and never adds one.
        strict = store.valid_mask("seq/0", 0, "l", min_confidence=200)
        share = strict.sum() / (self.disparity[0] > 0).sum()
        self.assertAlmostEqual(share, 56 / 255, delta=0.02)
        # Resized and flipped, the confidence follows the same pixels as the hint; a pixel it
        # drops is a hole (-0.0, as the reference writes a hole).
        size = (100, 333)
        expected = np.where(store.confidence("seq/0", 0, "l", size=size, flip=True) >= 200,
                            store.hint("seq/0", 0, "l", size=size, flip=True), np.float32(-0.0))
        got = store.hint("seq/0", 0, "l", size=size, flip=True, min_confidence=200)
        self.assertEqual(got.tobytes(), expected.tobytes())
        with self.assertRaisesRegex(ValueError, "min_confidence must be in 0..255"):
            store.hint("seq/0", 0, "l", min_confidence=300)

    def test_a_store_without_confidence_refuses_min_confidence_by_name(self):
        path = os.path.join(self.folder.name, "plain.h5")
        write_store(path, self.disparity, schema_version=2)
        store = depth_hints_store.HintStore(path)
        self.assertFalse(store.has_confidence())
        self.assertEqual(store.hint("seq/0", 0, "l").shape, (HEIGHT, WIDTH))
        with self.assertRaisesRegex(depth_hints_store.HintStoreError,
                                    "plain.h5: min_confidence needs /hints/confidence"):
            store.hint("seq/0", 0, "l", min_confidence=10)
        with self.assertRaisesRegex(depth_hints_store.HintStoreError, "no /hints/confidence"):
            store.confidence("seq/0", 0, "l")

    def test_failed_rows_and_unknown_schema_are_refused(self):
        path = os.path.join(self.folder.name, "failed.h5")
        write_store(path, self.disparity, failed_rows=[1])
        store = depth_hints_store.HintStore(path)
        self.assertEqual(store.images(), [("seq/0", 0, "l")])
        with self.assertRaisesRegex(depth_hints_store.HintStoreError, "no hint for 'seq/1 1 l'"):
            store.hint("seq/1", 1, "l")
        future = os.path.join(self.folder.name, "future.h5")
        write_store(future, self.disparity, schema_version=5)
        with self.assertRaisesRegex(depth_hints_store.HintStoreError,
                                    "unsupported hint store schema_version 5"):
            depth_hints_store.HintStore(future).hint("seq/0", 0, "l")


if __name__ == "__main__":
    unittest.main(verbosity=2)
