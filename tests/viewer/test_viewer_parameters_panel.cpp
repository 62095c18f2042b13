// The Parameters panel in the whole window through the real OSMesa path: every value is fully visible
// (its field is as wide as its text needs and lies inside the part of the table that shows without
// scrolling), at the default window size and a smaller one, also for a long value. Read back from the
// figure recipe beside the PNG (widgets/parameters_panel.cpp records what each row drew, in pixels).

#include "tests/viewer/viewer_test_support.hpp"

namespace haptoscope::viewer_test {
namespace {

nlohmann::json render_window(const fs::path& scratch, const std::string& size,
                             const std::string& extra = "") {
  const std::string png = (scratch / ("window_" + size + ".png")).string();
  auto r = render(session_args(scratch) + " --step 2 --size " + size + " " + extra + " --out " + png);
  EXPECT_EQ(r.exit_code, 0) << r.output;
  if (r.exit_code != 0) return nlohmann::json::object();
  return read_json(scratch / ("window_" + size + ".json"))["panel_settings"]["parameters"];
}

// Every numeric value's field holds its text and lies inside the table's visible width.
void expect_values_visible(const nlohmann::json& params, const std::string& size) {
  ASSERT_TRUE(params.contains("rows")) << size << ": " << params.dump();
  const auto& rows = params["rows"];
  ASSERT_GE(rows.size(), 30u) << size << ": every parameter of METHOD.md has a row";
  const double left = params["table_x"][0].get<double>(), right = params["table_x"][1].get<double>();
  int numeric = 0;
  for (const auto& row : rows) {
    const double x0 = row["field"][0].get<double>(), x1 = row["field"][2].get<double>();
    EXPECT_GE(x0, left) << size << ": " << row.dump();
    EXPECT_LE(x1, right + 0.5) << size << ": the value field reaches past the panel: " << row.dump();
    if (row["text_width"].get<double>() == 0.0) continue;  // a checkbox
    ++numeric;
    EXPECT_GE(x1 - x0 + 0.5, row["text_width"].get<double>())
        << size << ": the value's text is clipped: " << row.dump();
  }
  EXPECT_GE(numeric, 25);
}

TEST(ViewerParametersPanel, EveryValueIsFullyVisibleAtTheDefaultAndASmallerWindow) {
  const fs::path scratch = scratch_dir();
  const nlohmann::json wide = render_window(scratch, "1600x1000");
  expect_values_visible(wide, "1600x1000");
  ASSERT_TRUE(wide.contains("rows"));
  for (const auto& row : wide["rows"])  // at the default size the names are not cut either
    EXPECT_EQ(row["shown_name"], row["name"]) << row.dump();
  EXPECT_GE(wide["field_width"].get<double>(), 60.0) << "room for a number, not one character";

  const nlohmann::json narrow = render_window(scratch, "1280x800");
  expect_values_visible(narrow, "1280x800");
  ASSERT_TRUE(narrow.contains("rows"));
  for (const auto& row : narrow["rows"]) {  // a cut name keeps its start and says it is cut
    const std::string name = row["name"], shown = row["shown_name"];
    if (shown == name) continue;
    ASSERT_GE(shown.size(), 3u) << row.dump();
    EXPECT_EQ(shown.substr(shown.size() - 2), "..") << row.dump();
    EXPECT_EQ(name.rfind(shown.substr(0, shown.size() - 2), 0), 0u) << row.dump();
  }
  fs::remove_all(scratch);
}

TEST(ViewerParametersPanel, ALongValueWidensTheValueColumn) {
  const fs::path scratch = scratch_dir();
  const nlohmann::json params = render_window(scratch, "1600x1000", "--set icp_convergence=0.000123457");
  expect_values_visible(params, "1600x1000 long value");
  ASSERT_TRUE(params.contains("rows"));
  bool found = false;
  for (const auto& row : params["rows"]) {
    if (row["name"] != "icp_convergence") continue;
    found = true;
    EXPECT_EQ(row["value"], "0.000123457");  // all six significant digits shown
  }
  EXPECT_TRUE(found);
  fs::remove_all(scratch);
}

}  // namespace
}  // namespace haptoscope::viewer_test
