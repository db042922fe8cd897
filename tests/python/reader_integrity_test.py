"""depth_hints_store refuses what the C++ reader refuses (lib/store/store_open.h): a done row
without a chunk, a virtual dataset, other dtypes, linked groups, a camera that is not the
reference's, too many rows, attributes that do not match attributes_sha256.
  reader_integrity_test.py   (needs no other file)
"""

import os
import tempfile
import unittest

import h5py
import numpy as np

import depth_hints_store
from reader_confidence_test import write_store

Error = depth_hints_store.HintStoreError


class ReaderRefusesDamage(unittest.TestCase):
    def setUp(self):
        self.folder = tempfile.TemporaryDirectory()
        self.path = os.path.join(self.folder.name, "store.h5")
        rng = np.random.default_rng(4)
        self.disparity = rng.integers(0, 2000, (3, 16, 32)).astype(np.int16)
        write_store(self.path, self.disparity, schema_version=4)

    def tearDown(self):
        self.folder.cleanup()

    def read(self, path=None):
        store = depth_hints_store.HintStore(path or self.path)
        return [store.hint(sequence, frame, side) for sequence, frame, side in store.images()]

    def edit(self, change):
        with h5py.File(self.path, "r+") as file:
            change(file)

    def test_a_sealed_store_reads_and_its_digest_covers_every_attribute(self):
        self.assertEqual(len(self.read()), 3)
        self.edit(lambda f: f.attrs.__setitem__("tool_version", "other"))
        with self.assertRaisesRegex(Error, "store.h5: damaged store: its root attributes do not "
                                           "match their SHA-256 'attributes_sha256'"):
            self.read()
        self.edit(lambda f: f.attrs.__delitem__("attributes_sha256"))
        with self.assertRaisesRegex(Error, "'attributes_sha256' is missing"):
            self.read()

    # Finding 10: a done row without a chunk read as zeros.
    def test_a_done_row_without_its_chunk_is_refused(self):
        def drop_row_1(file):
            old = file["hints/disparity"]
            data, chunks = old[()], old.chunks
            del file["hints/disparity"]
            new = file.create_dataset("hints/disparity", shape=data.shape, dtype=data.dtype,
                                      chunks=chunks, compression="gzip")
            new[0], new[2] = data[0], data[2]
        self.edit(drop_row_1)
        store = depth_hints_store.HintStore(self.path)
        np.testing.assert_array_equal(store.hint("seq/0", 0, "l") > 0, self.disparity[0] > 0)
        with self.assertRaisesRegex(Error, "row 1 is marked done, but /hints/disparity has no "
                                           "chunk for it"):
            store.hint("seq/1", 1, "l")

    # Finding 10: a virtual dataset whose source moved read as zeros.
    def test_a_virtual_dataset_is_refused(self):
        source = os.path.join(self.folder.name, "source.h5")
        with h5py.File(source, "w") as file:
            file["d"] = self.disparity

        def make_virtual(file):
            layout = h5py.VirtualLayout(shape=self.disparity.shape, dtype=np.int16)
            layout[:] = h5py.VirtualSource(source, "d", shape=self.disparity.shape)
            del file["hints/disparity"]
            file["hints"].create_virtual_dataset("disparity", layout)
        self.edit(make_virtual)
        os.remove(source)
        with self.assertRaisesRegex(Error, "dataset /hints/disparity keeps its data in other "
                                           "files"):
            self.read()

    # Finding 11: float32 or int32 hints were converted or clamped silently.
    def test_other_dtypes_are_refused(self):
        for dtype in (np.float32, np.int32):
            with self.subTest(dtype=dtype):
                def retype(file):
                    del file["hints/disparity"]
                    file.create_dataset("hints/disparity", data=self.disparity.astype(dtype),
                                        chunks=(1, 16, 32))
                self.edit(retype)
                with self.assertRaisesRegex(Error, "/hints/disparity must be \\[N,16,32\\] of "
                                                   "int16"):
                    self.read()
        self.setUp()
        self.edit(lambda f: (f["index"].__delitem__("frame"),
                             f["index"].create_dataset("frame", data=np.arange(3, dtype=np.int64))))
        with self.assertRaisesRegex(Error, "/index/frame is \\(3,\\) of int64"):
            self.read()

    # Finding 12: /hints or /index as a soft or external link was followed.
    def test_linked_groups_are_refused(self):
        other = os.path.join(self.folder.name, "other.h5")
        write_store(other, self.disparity, schema_version=3)
        for group in ("hints", "index"):
            for link in ("soft", "external"):
                with self.subTest(group=group, link=link):
                    write_store(self.path, self.disparity, schema_version=4)

                    def relink(file):
                        file.move(group, "elsewhere")
                        file[group] = (h5py.SoftLink("/elsewhere") if link == "soft"
                                       else h5py.ExternalLink(other, "/" + group))
                    self.edit(relink)
                    with self.assertRaisesRegex(Error, f"/{group} is an? {link} link"):
                        self.read()

    # Finding 7: NaN, negative, 0 or inf camera values, or a one-bit flip of fx, reached readers.
    def test_a_camera_other_than_the_reference_is_refused(self):
        fx = np.float32(0.58 * 32)
        flipped = (np.array([fx]).view(np.uint32) ^ np.uint32(1 << 17)).view(np.float32)[0]
        for name, value in (("fx", np.nan), ("fx", -fx), ("baseline", 0.0), ("cy", np.inf),
                            ("fx", flipped)):
            with self.subTest(name=name, value=value):
                write_store(self.path, self.disparity, schema_version=3)  # no digest to help
                self.edit(lambda f: f.attrs.__setitem__(name, np.float32(value)))
                with self.assertRaisesRegex(Error, f"bad hint store: its camera {name} is"):
                    self.read()

    # Finding 16: a store declaring millions of rows made readers allocate gigabytes.
    def test_more_rows_than_the_cap_are_refused(self):
        def grow(file):
            for name in ("disparity", "setting"):
                dtype = file["hints"][name].dtype
                del file["hints"][name]
                file["hints"].create_dataset(name, shape=(depth_hints_store.MAX_STORE_ROWS + 1,
                                                          16, 32), dtype=dtype,
                                             chunks=(1, 16, 32))
        self.edit(grow)
        with self.assertRaisesRegex(Error, "declares 1000001 entries, more than the 1000000"):
            self.read()


if __name__ == "__main__":
    unittest.main(verbosity=2)
