"""Random single-bit flips (seeded) in the stored bytes of every dataset and the value of every
root attribute of the shared KITTI store: depth_hints_store either refuses the store or returns
exactly what it returned before, never another value (issue 25, item 5).
  reader_flip_campaign_test.py DIR   (DIR/kitti.h5 made by make_reader_store.sh)
"""

import os
import random
import shutil
import tempfile
import unittest

import h5py
import numpy as np

import depth_hints_store
from reader_fixture import run_tests_on_store_dir

FLIPS_PER_DATASET = 8
FLIPS_PER_ATTRIBUTE = 2


def everything_read(path):
    """All the package returns for the store, as bytes; HintStoreError when it refuses."""
    store = depth_hints_store.HintStore(path)
    parts = []
    for image in store.images():
        parts.append(repr((image, store.calibration(*image), store.source_size(*image))).encode())
        parts.append(store.hint(*image).tobytes())
        parts.append(store.hint(*image, size=(96, 320), flip=True).tobytes())
    return b"".join(parts)


def stored_ranges(path, name):
    """(offset, size) of every stored chunk of a dataset, or of its contiguous data."""
    with h5py.File(path, "r") as file:
        dataset = file[name]
        if dataset.chunks is None:
            return [(dataset.id.get_offset(), dataset.id.get_storage_size())]
        ranges = []
        for k in range(dataset.id.get_num_chunks()):
            info = dataset.id.get_chunk_info(k)
            ranges.append((info.byte_offset, info.size))
        return ranges


def flip_file_bit(path, offset, bit):
    with open(path, "r+b") as file:
        file.seek(offset)
        byte = file.read(1)[0]
        file.seek(offset)
        file.write(bytes([byte ^ (1 << bit)]))


def flip_attribute_bit(path, name, bit):
    """Flips one bit of a root attribute's value (of a string: of its UTF-8 bytes) via h5py."""
    with h5py.File(path, "r+") as file:
        attribute = h5py.h5a.open(file.id, name.encode())
        value = file.attrs[name]
        if isinstance(value, str):
            data = bytearray(value.encode("utf-8"))
            data[bit // 8 % len(data)] ^= 1 << (bit % 8)
            text = data.decode("utf-8", errors="surrogateescape")
            try:
                text.encode("utf-8")
            except UnicodeEncodeError:  # not UTF-8 any more: h5py cannot write it as text
                return False
            file.attrs.modify(name, text)
        else:
            array = np.array(value, dtype=attribute.dtype)
            raw = bytearray(array.tobytes())
            raw[bit // 8 % len(raw)] ^= 1 << (bit % 8)
            file.attrs.modify(name, np.frombuffer(bytes(raw), dtype=attribute.dtype)
                              .reshape(array.shape))
        return True


class FlipCampaign(unittest.TestCase):
    def test_every_flip_is_refused_or_changes_nothing_the_package_returns(self):
        store_dir = os.environ["STORE_DIR"]
        with tempfile.TemporaryDirectory() as folder:
            pristine = os.path.join(store_dir, "kitti.h5")
            path = os.path.join(folder, "kitti.h5")
            shutil.copyfile(pristine, path)
            before = everything_read(path)
            rng = random.Random(25)
            silent, refused, flips = [], 0, 0

            def outcome(what):
                nonlocal refused, flips
                flips += 1
                try:
                    if everything_read(path) != before:
                        silent.append(what)
                except depth_hints_store.HintStoreError:
                    refused += 1
                shutil.copyfile(pristine, path)

            with h5py.File(path, "r") as file:
                names = [f"hints/{name}" for name in file["hints"]]
                names += [f"index/{name}" for name in file["index"]]
                attributes = list(file.attrs)
            for name in names:
                ranges = stored_ranges(path, name)
                for _ in range(FLIPS_PER_DATASET):
                    offset, size = rng.choice(ranges)
                    at, bit = offset + rng.randrange(size), rng.randrange(8)
                    flip_file_bit(path, at, bit)
                    outcome(f"{name} byte {at} bit {bit}")
            for name in attributes:
                for _ in range(FLIPS_PER_ATTRIBUTE):
                    bit = rng.randrange(64)
                    if flip_attribute_bit(path, name, bit):
                        outcome(f"attribute {name} bit {bit}")
            print(f"{flips} flips, {refused} refused, {flips - refused - len(silent)} changed "
                  "nothing the package returns")
            self.assertEqual(silent, [])
            self.assertGreater(refused, flips // 2)


if __name__ == "__main__":
    import sys
    os.environ["STORE_DIR"] = sys.argv[1] if len(sys.argv) > 1 else ""
    run_tests_on_store_dir()
