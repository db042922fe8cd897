// Plain h5py (Debian's python3-h5py, no plugins) reads a store as documented in hint_store.h.
#include <fmt/ranges.h>

#include "store/hint_encoding.h"
#include "store/store_attributes.h"
#include "store_test_data.h"

namespace depth_hints::testing {
namespace {

// A Python string literal; the test strings need only quotes and backslashes escaped.
std::string PyString(const std::string& text) {
  std::string quoted = "'";
  for (const char c : text) {
    if (c == '\\' || c == '\'') quoted += '\\';
    quoted += c;
  }
  return quoted + "'";
}

std::string PyIntList(const std::vector<int>& values) {
  return "[" + fmt::format("{}", fmt::join(values, ", ")) + "]";
}

TEST(H5pyCompatTest, PlainH5pyReadsHintsIndexAndAttributes) {
  const auto dir = MakeScratchDir("h5py");
  const cv::Size size(64, 24);
  const TestStore store = WriteTestStore(dir, size, 15, 11);
  const StoreAttributes& attributes = store.attributes;

  std::string rows;
  for (size_t row = 0; row < store.records.size(); ++row) {
    const ImageRecord& record = store.records[row];
    const std::string calibration =
        record.calibration ? fmt::format("('{:.9g}', '{:.9g}', '{:.9g}')", record.calibration->fx,
                                         record.calibration->baseline, record.calibration->doffs)
                           : "None";
    rows += fmt::format("    ({}, {}, b'{}', {}, {}, '{:.9g}', {}, {}, {}),\n",
                        PyString(record.id.sequence), record.id.frame, SideLetter(record.id.side),
                        record.source_width, record.source_height, record.coverage,
                        static_cast<int>(record.status), PyString(record.error), calibration);
    if (record.status == ImageStatus::kDone) {
      const FusedHint& hint = store.hints[row];
      WriteBytes(dir / fmt::format("disparity_{}.bin", row), hint.disparity.data,
                 hint.disparity.total() * 2);
      WriteBytes(dir / fmt::format("setting_{}.bin", row), hint.setting.data, hint.setting.total());
    }
  }
  std::vector<int> block_sizes, num_disparities;
  for (const SweepSetting& setting : attributes.sweep.settings) {
    block_sizes.push_back(setting.block_size);
    num_disparities.push_back(setting.num_disparities);
  }
  const HintCamera& camera = attributes.camera;
  const std::string script = fmt::format(
      R"(
import re
import h5py, numpy as np

H, W = {height}, {width}
rows = [
{rows}]
f = h5py.File('hints.h5', 'r')
a = f.attrs
for name, value in [('schema_version', 4), ('width', W), ('height', H), ('disparity_scale', 16),
                    ('hole_setting', 255), ('hole_disparity', 0), ('sgbm_p1', {p1}),
                    ('sgbm_p2', {p2}), ('sgbm_speckle_range', {speckle_range}),
                    ('sgbm_speckle_window_size', {speckle_window_size})]:
    assert isinstance(a[name], np.int32) and a[name] == value, (name, a[name])
for name, text in [('fx', '{fx:.9g}'), ('fy', '{fy:.9g}'), ('cx', '{cx:.9g}'),
                   ('cy', '{cy:.9g}'), ('baseline', '{baseline:.9g}')]:
    assert isinstance(a[name], np.float32) and a[name] == np.float32(text), (name, a[name])
for name, values in [('sweep_block_size', {block_sizes}),
                     ('sweep_num_disparities', {num_disparities})]:
    assert isinstance(a[name], np.ndarray) and a[name].dtype == np.int32, name
    assert a[name].tolist() == values, (name, a[name])
for name, value in [('tool_version', {tool_version}), ('source_root', {source_root}),
                    ('split_path', {split_path}), ('split_sha256', {split_sha256}),
                    ('align_corners', 'true'), ('hole_rule', {hole_rule}),
                    ('inverse_intrinsics', {inverse_intrinsics}), ('matcher', 'opencv')]:
    assert isinstance(a[name], str) and a[name] == value, (name, a[name])
assert re.fullmatch(r'\d{{4}}-\d\d-\d\dT\d\d:\d\d:\d\dZ', a['created_utc']), a['created_utc']

disparity, setting = f['hints/disparity'], f['hints/setting']
for d, dtype, fill in [(disparity, np.int16, 0), (setting, np.uint8, 255)]:
    assert d.dtype == dtype and d.shape == (len(rows), H, W) and d.chunks == (1, H, W), d
    assert d.shuffle and d.compression == 'gzip' and d.compression_opts == {deflate_level}, d
    assert d.fillvalue == fill, d.fillvalue

index = f['index']
assert h5py.check_string_dtype(index['sequence'].dtype).encoding == 'utf-8'
assert h5py.check_string_dtype(index['error'].dtype).encoding == 'utf-8'
assert index['side'].dtype == np.dtype('S1')
for name, dtype in [('frame', np.int32), ('source_width', np.int32), ('source_height', np.int32),
                    ('coverage', np.float32), ('status', np.int8), ('fx', np.float32),
                    ('baseline', np.float32), ('doffs', np.float32)]:
    assert index[name].dtype == dtype, name
sequence = index['sequence'].asstr()[:]
error = index['error'].asstr()[:]
for i, (seq, frame, side, sw, sh, coverage, status, err, calibration) in enumerate(rows):
    stored = [index[name][i] for name in ('fx', 'baseline', 'doffs')]
    if calibration is None:
        assert all(np.isnan(value) for value in stored), (i, stored)
    else:
        assert stored == [np.float32(value) for value in calibration], (i, stored)
    assert sequence[i] == seq and index['frame'][i] == frame and index['side'][i] == side, i
    assert index['source_width'][i] == sw and index['source_height'][i] == sh, i
    assert index['coverage'][i] == np.float32(coverage), (i, index['coverage'][i])
    assert index['status'][i] == status and error[i] == err, (i, error[i])
    if status == 1:
        expected = np.fromfile(f'disparity_{{i}}.bin', '<i2').reshape(H, W)
        assert np.array_equal(disparity[i], expected), i
        expected = np.fromfile(f'setting_{{i}}.bin', np.uint8).reshape(H, W)
        assert np.array_equal(setting[i], expected), i
    else:
        assert not disparity[i].any() and (setting[i] == 255).all(), i
print('h5py read', len(rows), 'rows')
)",
      fmt::arg("height", size.height), fmt::arg("width", size.width), fmt::arg("rows", rows),
      fmt::arg("p1", attributes.sweep.common.p1), fmt::arg("p2", attributes.sweep.common.p2),
      fmt::arg("speckle_range", attributes.sweep.common.speckle_range),
      fmt::arg("speckle_window_size", attributes.sweep.common.speckle_window_size),
      fmt::arg("fx", camera.fx), fmt::arg("fy", camera.fy), fmt::arg("cx", camera.cx),
      fmt::arg("cy", camera.cy), fmt::arg("baseline", camera.baseline),
      fmt::arg("block_sizes", PyIntList(block_sizes)),
      fmt::arg("num_disparities", PyIntList(num_disparities)),
      fmt::arg("tool_version", PyString(attributes.tool_version)),
      fmt::arg("source_root", PyString(attributes.source_root)),
      fmt::arg("split_path", PyString(attributes.split_path)),
      fmt::arg("split_sha256", PyString(attributes.split_sha256)),
      fmt::arg("hole_rule", PyString(NameOf(attributes.holes.rule))),
      fmt::arg("inverse_intrinsics", PyString(attributes.inverse_intrinsics)),
      fmt::arg("deflate_level", kDefaultDeflateLevel));
  std::string output;
  ASSERT_EQ(RunPython(dir, script, &output), 0) << output;
  EXPECT_NE(output.find("h5py read 15 rows"), std::string::npos) << output;
}

}  // namespace
}  // namespace depth_hints::testing
