"""depth_hints_store against the reference trainer's way of reading hints, bit for bit.

For every image of a store of the shared KITTI frames, HintStore.hint equals the store's .npy
export read as the trainer does: np.load(path)[0], np.fliplr for flipped samples, then
cv2.resize(..., (W, H), interpolation=cv2.INTER_NEAREST), at two training sizes.
  reader_parity_test.py DIR   (DIR holds kitti.h5 and npy/, from make_reader_store.sh)
"""

import os
import pickle
import sys
import unittest

import cv2
import h5py
import numpy as np

import depth_hints_store
import reader_fixture

TRAINING_SIZES = [(192, 640), (96, 320)]  # (height, width): monodepth2's default and half of it
STORE_DIR = None


def npy_path(image):
    sequence, frame, side = image
    camera = "image_02" if side == "l" else "image_03"
    return os.path.join(STORE_DIR, "npy", sequence, camera, f"{frame:010d}.npy")


def trainer_hint(image, size, flip):
    """mono_dataset.py's hint loading, on an exported .npy file."""
    depth = np.load(npy_path(image))[0]
    if flip:
        depth = np.fliplr(depth)
    height, width = size
    return cv2.resize(depth, dsize=(width, height), interpolation=cv2.INTER_NEAREST)


def same_bits(a, b):
    return a.dtype == b.dtype and a.shape == b.shape and a.tobytes() == b.tobytes()


class ParityWithExportedNpy(unittest.TestCase):
    @classmethod
    def setUpClass(cls):
        cls.store = depth_hints_store.HintStore(os.path.join(STORE_DIR, "kitti.h5"))
        cls.images = cls.store.images()

    def test_every_exported_image_is_checked(self):
        exported = sum(
            sum(name.endswith(".npy") for name in files)
            for _, _, files in os.walk(os.path.join(STORE_DIR, "npy")))
        self.assertGreater(len(self.images), 0)
        self.assertEqual(len(self.images), exported)

    def test_hint_equals_trainer_read_of_npy_at_training_sizes(self):
        for image in self.images:
            for size in TRAINING_SIZES:
                for flip in (False, True):
                    with self.subTest(image=image, size=size, flip=flip):
                        expected = trainer_hint(image, size, flip)
                        self.assertTrue(same_bits(self.store.hint(*image, size=size, flip=flip),
                                                  expected))

    def test_hint_at_store_resolution_equals_npy(self):
        for image in self.images:
            with self.subTest(image=image):
                expected = np.load(npy_path(image))[0]
                self.assertTrue(same_bits(self.store.hint(*image), expected))
                # Holes are 0 with the reference's sign (same_bits above compares it with the
                # export, which is the reference's bytes): -0.0 mostly, never a negative depth.
                hint = self.store.hint(*image)
                self.assertTrue(np.signbit(hint[hint == 0]).mean() > 0.9)
                self.assertFalse((hint < 0).any())

    def test_valid_mask_is_the_trainers_hint_greater_than_zero(self):
        for image in self.images:
            for size in TRAINING_SIZES:
                with self.subTest(image=image, size=size):
                    expected = trainer_hint(image, size, flip=False) > 0
                    mask = self.store.valid_mask(*image, size=size)
                    self.assertTrue(same_bits(mask, expected))
                    self.assertGreater(mask.mean(), 0.5)

    def test_disparity_and_metric_depth_agree_with_hint(self):
        # KITTI 2011_09_26 rectified colour pair: P_rect_02[0,0] and the P_rect_02/03 offsets.
        fx, baseline = 721.5377, (44.85728 + 339.5242) / 721.5377
        for image in self.images:
            # The store has the day's calibration from calib_cam_to_cam.txt, as float32.
            stored = self.store.calibration(*image)
            np.testing.assert_allclose(stored, (fx, baseline, 0.0), rtol=1e-7, atol=0)
            for size in [None] + TRAINING_SIZES:
                with self.subTest(image=image, size=size):
                    hint = self.store.hint(*image, size=size)
                    disparity = self.store.disparity(*image, size=size)
                    metric = self.store.metric_depth(*image, size=size)
                    valid = hint > 0
                    np.testing.assert_array_equal(disparity > 0, valid)
                    np.testing.assert_array_equal(metric > 0, valid)
                    # The store's camera is fx = 0.58 * width, baseline 0.1 at every size.
                    width = hint.shape[1]
                    np.testing.assert_allclose(disparity[valid] * hint[valid],
                                               np.float32(0.58 * width * 0.1), rtol=1e-5)
                    # Metric depth is the same scene in metres: hint * fx * baseline /
                    # (0.058 * source width), whatever the hint and training sizes.
                    _, source_width = self.store.source_size(*image)
                    self.assertEqual(source_width, 1242)
                    np.testing.assert_allclose(metric[valid] / hint[valid],
                                               fx * baseline / (0.058 * source_width), rtol=1e-5)
                    # A calibration given by hand takes the place of the stored one.
                    doubled = self.store.metric_depth(*image, size=size, baseline=2 * baseline)
                    np.testing.assert_allclose(doubled[valid], 2 * metric[valid], rtol=1e-6)

    def test_unknown_images_and_bad_files_are_named(self):
        sequence, frame, side = self.images[0]
        with self.assertRaisesRegex(depth_hints_store.HintStoreError, "kitti.h5.*no hint for"):
            self.store.hint(sequence, frame + 100000, side)
        missing = depth_hints_store.HintStore(os.path.join(STORE_DIR, "no_such_store.h5"))
        with self.assertRaisesRegex(depth_hints_store.HintStoreError,
                                    "no_such_store.h5: cannot open"):
            missing.hint(sequence, frame, side)

    def test_pickles_before_and_after_opening(self):
        fresh = depth_hints_store.HintStore(os.path.join(STORE_DIR, "kitti.h5"))
        self.assertIsNone(fresh._file, "the file must not open in __init__")
        image = self.images[-1]
        expected = fresh.hint(*image, size=TRAINING_SIZES[0])
        copy = pickle.loads(pickle.dumps(fresh))
        self.assertIsNone(copy._file)
        self.assertTrue(same_bits(copy.hint(*image, size=TRAINING_SIZES[0]), expected))


def read_pfm(path):
    """A one-channel little- or big-endian PFM, top row first."""
    with open(path, "rb") as file:
        assert file.readline().strip() == b"Pf"
        width, height = map(int, file.readline().split())
        scale = float(file.readline())
        values = np.fromfile(file, "<f4" if scale < 0 else ">f4", width * height)
    return np.flipud(values.reshape(height, width))


class MetricDepthOfACalibratedLayoutStore(unittest.TestCase):
    def test_middlebury_depth_uses_focal_length_baseline_and_doffs(self):
        store = depth_hints_store.HintStore(os.path.join(STORE_DIR, "middlebury.h5"))
        image = ("2014-MiddEval3-trainingQ/Motorcycle", 0, "l")
        self.assertEqual(store.images(), [image])
        fx, baseline, doffs = store.calibration(*image)
        self.assertAlmostEqual(fx, 999.421, places=3)
        self.assertAlmostEqual(baseline, 0.193001, places=6)  # calib.txt's 193.001 mm
        self.assertAlmostEqual(doffs, 32.778, places=3)
        self.assertEqual(store.source_size(*image), (497, 741))
        depth = store.metric_depth(*image)
        with h5py.File(store.path, "r") as file:
            scene = os.path.join(file.attrs["source_root"], image[0])
        truth = read_pfm(os.path.join(scene, "disp0GT.pfm"))  # disparity px, inf = none
        scored = (depth > 0) & np.isfinite(truth)
        self.assertGreater(scored.mean(), 0.8)
        truth_depth = fx * baseline / (truth[scored] + doffs)
        relative = np.abs(depth[scored] - truth_depth) / truth_depth
        self.assertLess(relative.mean(), 0.05)
        # Without doffs the same disparities give depths about a third too far away.
        far = store.metric_depth(*image, doffs=0.0)
        self.assertGreater(np.median(far[scored] / depth[scored]), 1.3)


class NearestIndicesEqualOpenCv(unittest.TestCase):
    # Common sizes, pairs where floor(i * source / target) in exact arithmetic would pick
    # another pixel than OpenCV's double-precision formula, and random pairs.
    @staticmethod
    def size_pairs():
        sizes = [1, 2, 3, 7, 96, 191, 192, 320, 321, 374, 375, 376, 640, 1023, 1024, 1242, 2048]
        pairs = [(source, target) for source in sizes for target in sizes]
        pairs += [(1434, 376), (670, 166), (1678, 840), (574, 1200)]
        random = np.random.default_rng(8)
        pairs += [tuple(int(n) for n in random.integers(1, 2500, 2)) for _ in range(2000)]
        return pairs

    def test_many_sizes_down_and_up(self):
        for source, target in self.size_pairs():
            with self.subTest(source=source, target=target):
                ramp = np.arange(source, dtype=np.float32)[np.newaxis, :]
                expected = cv2.resize(ramp, (target, 1), interpolation=cv2.INTER_NEAREST)
                picked = depth_hints_store.nearest_indices(source, target)
                np.testing.assert_array_equal(picked, expected[0].astype(np.intp))


if __name__ == "__main__":
    STORE_DIR = sys.argv[1]
    reader_fixture.run_tests_on_store_dir()
