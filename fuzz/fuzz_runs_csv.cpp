// libFuzzer target: a campaign's runs.csv, as `merge` and `--resume` read it. The first byte
// picks the campaign size (1 to 256 runs), the rest is the file, checked against the header of a
// campaign that varies faults.0.loss. Contract: read_header and scan_runs_file parse or throw
// io::InputError; every row kept has an index in [0, runs), once, and the kept rows written out
// sort (sort_runs_file) into increasing indices.
#include <vector>

#include "fuzz_support.hpp"
#include "rotorftc/campaign/runs_table.hpp"
#include "rotorftc/text/csv.hpp"

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  using namespace rotorftc;
  if (size == 0) return 0;
  const std::int64_t runs = 1 + data[0];
  const fuzz::fs::path file = fuzz::scratch_dir() / "runs.csv";
  fuzz::write_input(file, data + 1, size - 1);
  const std::vector<std::string> header = campaign::runs_header({"faults.0.loss"});
  fuzz::expect_parse_or_input_error([&] {
    (void)campaign::read_header(file);
    std::vector<bool> done(static_cast<std::size_t>(runs), false);
    std::size_t dropped = 0;
    std::vector<std::int64_t> repeated;
    std::string kept = io::join_csv(header);
    std::vector<bool> seen(static_cast<std::size_t>(runs), false);
    const std::int64_t n = campaign::scan_runs_file(
        file, header, runs, &done, &dropped, &repeated,
        [&](std::int64_t index, const std::string& line) {
          if (index < 0 || index >= runs || seen[static_cast<std::size_t>(index)])
            fuzz::finding("scan_runs_file kept an index out of range or twice");
          seen[static_cast<std::size_t>(index)] = true;
          if (campaign::row_index(line) != index) fuzz::finding("row_index disagrees with scan");
          kept += line;
        });
    if (n < 0 || n > runs) fuzz::finding("scan_runs_file: kept count out of range");
    const fuzz::fs::path out = fuzz::scratch_dir() / "runs_sorted.csv";
    fuzz::write_input(out, reinterpret_cast<const std::uint8_t*>(kept.data()), kept.size());
    fuzz::expect_no_throw("sort_runs_file on the kept rows", [&] {
      campaign::sort_runs_file(out);
      std::vector<bool> again(static_cast<std::size_t>(runs), false);
      std::int64_t last = -1;
      std::size_t d2 = 0;
      campaign::scan_runs_file(out, header, runs, &again, &d2, nullptr,
                               [&](std::int64_t index, const std::string&) {
                                 if (index <= last) fuzz::finding("sorted rows out of order");
                                 last = index;
                               });
      if (d2 != 0) fuzz::finding("the kept rows did not all read back");
    });
  });
  return 0;
}
