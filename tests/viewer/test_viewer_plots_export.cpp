// Plots as vector figures and data through the real headless path (haptoscope-render, OSMesa + VTK
// GL2PS; issue 5 §3): `render --panel plots --out FILE.pdf|.eps` writes a vector PDF / EPS (path
// operators drawing the series, no raster image) with FILE.csv of the data beside, `--out FILE.csv`
// the data alone; the CSV holds exactly the values of the recognition run (checked against
// `haptoscope run --json` of the same parameters: weights bit for bit, ranks from the object names);
// `figure RECIPE.json` reproduces the PDF; vector output of another panel is refused.

#include <cmath>
#include <regex>

#include "tests/viewer/viewer_test_support.hpp"

namespace haptoscope::viewer_test {
namespace {

std::string read_text(const fs::path& p) {
  std::ifstream in(p, std::ios::binary);
  std::stringstream ss;
  ss << in.rdbuf();
  return ss.str();
}

std::size_t count_matches(const std::string& text, const std::regex& re) {
  return static_cast<std::size_t>(
      std::distance(std::sregex_iterator(text.begin(), text.end(), re), std::sregex_iterator()));
}

std::vector<std::vector<std::string>> read_csv(const fs::path& p) {
  std::ifstream in(p);
  std::vector<std::vector<std::string>> rows;
  std::string line;
  while (std::getline(in, line)) {
    std::vector<std::string> fields;
    std::stringstream ss(line);
    std::string f;
    while (std::getline(ss, f, ',')) fields.push_back(f);
    if (!line.empty() && line.back() == ',') fields.push_back("");
    rows.push_back(fields);
  }
  return rows;
}

// Pixels in the series colour (31, 119, 180) of a page rendered from the vector file.
int series_pixels(const fs::path& png) {
  const cv::Mat img = read_png(png);
  int n = 0;
  for (int y = 0; y < img.rows; ++y)
    for (int x = 0; x < img.cols; ++x) {
      const cv::Vec3b p = img.at<cv::Vec3b>(y, x);
      if (std::abs(p[2] - 31) < 30 && std::abs(p[1] - 119) < 30 && std::abs(p[0] - 180) < 30) ++n;
    }
  return n;
}

CommandRun render_plots(const fs::path& scratch, const std::string& out, int step = 2) {
  return render(session_args(scratch) + " --step " + std::to_string(step) +
                " --panel plots --size 900x700 --out " + (scratch / out).string());
}

TEST(ViewerPlotsExport, PdfIsVectorGraphicsWithTheDataBeside) {
  const fs::path scratch = scratch_dir();
  auto r = render_plots(scratch, "plots.pdf");
  ASSERT_EQ(r.exit_code, 0) << r.output;
  const std::string pdf = read_text(scratch / "plots.pdf");
  ASSERT_GT(pdf.size(), 1000u);
  EXPECT_EQ(pdf.substr(0, 5), "%PDF-");
  EXPECT_NE(pdf.rfind("%%EOF"), std::string::npos);
  // VTK's OpenGL2 GL2PS exporter always lays the window background under the vectors as one image:
  // it must be the plain white background and nothing else (no plot drawn as pixels).
  const std::size_t image = pdf.find("/Subtype /Image");
  ASSERT_NE(image, std::string::npos);
  EXPECT_EQ(pdf.find("/Subtype /Image", image + 1), std::string::npos) << "one raster: the background";
  const std::size_t data = pdf.find("stream\n", image);
  ASSERT_NE(data, std::string::npos);
  const std::string pixels = pdf.substr(data + 7, 900 * 700 * 3);
  ASSERT_EQ(pixels.size(), 900u * 700u * 3u);
  EXPECT_EQ(pixels.find_first_not_of('\xff'), std::string::npos) << "the background raster is plain white";
  // Vector paths: moveto / lineto operators in the (uncompressed) page stream, many more than the
  // 4 steps x 3 series of the data (axes, ticks, markers, the current-step line).
  const std::size_t moves = count_matches(pdf, std::regex(R"([-0-9.]+ [-0-9.]+ m\b)"));
  const std::size_t lines = count_matches(pdf, std::regex(R"([-0-9.]+ [-0-9.]+ l\b)"));
  EXPECT_GE(moves, 12u) << "moveto operators";
  EXPECT_GE(lines, 12u) << "lineto operators";
  EXPECT_NE(pdf.find("(step) Tj"), std::string::npos) << "axis titles are PDF text";
  // A PDF reader (poppler) reads it without complaint and draws the series in their colour.
  auto ppm = run_command("pdftoppm -png -r 72 -singlefile " + (scratch / "plots.pdf").string() + " " +
                         (scratch / "page").string());
  ASSERT_EQ(ppm.exit_code, 0) << "pdftoppm (poppler-utils, scripts/setup): " << ppm.output;
  EXPECT_EQ(ppm.output, "") << "no syntax errors";
  EXPECT_GT(series_pixels(scratch / "page.png"), 200) << "the series lines are drawn";
  EXPECT_TRUE(fs::exists(scratch / "plots.csv"));
  EXPECT_TRUE(fs::exists(scratch / "plots.json"));
  const nlohmann::json recipe = read_json(scratch / "plots.json");
  EXPECT_EQ(recipe["output"], "pdf");
  EXPECT_EQ(recipe["panel"], "plots");
  fs::remove_all(scratch);
}

TEST(ViewerPlotsExport, EpsIsVectorPostScript) {
  const fs::path scratch = scratch_dir();
  auto r = render_plots(scratch, "plots.eps");
  ASSERT_EQ(r.exit_code, 0) << r.output;
  const std::string eps = read_text(scratch / "plots.eps");
  ASSERT_GT(eps.size(), 1000u);
  EXPECT_EQ(eps.substr(0, 4), "%!PS");
  EXPECT_NE(eps.find("EPSF"), std::string::npos);
  EXPECT_NE(eps.find("%%BoundingBox: 0 0 900 700"), std::string::npos);
  // GL2PS draws lines with its "L" procedure (x1 y1 x2 y2 L) and polygons with "T" triangles.
  const std::size_t segments = count_matches(eps, std::regex(R"([-0-9.]+ [-0-9.]+ L\n)"));
  EXPECT_GE(segments, 3u) << "the series polylines (4 steps: 3 segments each)";
  auto gs = run_command("gs -q -dSAFER -dBATCH -dNOPAUSE -dEPSCrop -sDEVICE=png16m -r72 -sOutputFile=" +
                        (scratch / "eps.png").string() + " " + (scratch / "plots.eps").string());
  ASSERT_EQ(gs.exit_code, 0) << "ghostscript (scripts/setup): " << gs.output;
  EXPECT_GT(series_pixels(scratch / "eps.png"), 200) << "the series lines are drawn";
  EXPECT_TRUE(fs::exists(scratch / "plots.csv"));
  fs::remove_all(scratch);
}

TEST(ViewerPlotsExport, CsvHoldsExactlyTheRunsValues) {
  const fs::path scratch = scratch_dir();
  auto r = render_plots(scratch, "data.csv");
  ASSERT_EQ(r.exit_code, 0) << r.output;
  EXPECT_FALSE(fs::exists(scratch / "data.png"));
  const auto rows = read_csv(scratch / "data.csv");
  ASSERT_FALSE(rows.empty());
  EXPECT_EQ(rows[0], (std::vector<std::string>{"step", "true_rank", "top1_weight", "pose_error_mm"}));

  // The reference: the same run (same parameters: served from the session's results) as JSON.
  std::string command = HAPTOSCOPE_EXE;  // in a subshell: its stderr (the cache note) is dropped
  command += " run " + session_args(scratch) + " --json " + kLightParams + " 2>/dev/null";
  auto run = run_command("sh -c '" + command + "'");
  ASSERT_EQ(run.exit_code, 0) << run.output;
  const nlohmann::json j = nlohmann::json::parse(run.output);
  const std::string truth = j["ground_truth"]["object"].get<std::string>();
  const auto& steps = j["steps"];
  ASSERT_EQ(rows.size(), steps.size() + 1) << "one line per step";
  for (std::size_t k = 0; k < steps.size(); ++k) {
    const auto& row = rows[k + 1];
    ASSERT_EQ(row.size(), 4u) << k;
    EXPECT_EQ(std::stoi(row[0]), steps[k]["step"].get<int>());
    const auto& hyps = steps[k]["hypotheses"];
    const double weight = hyps.empty() ? 0.0 : hyps[0]["weight"].get<double>();
    EXPECT_EQ(std::strtod(row[2].c_str(), nullptr), weight) << "step " << k << ": bit for bit";
    int rank = -1;
    for (std::size_t i = 0; i < hyps.size() && rank < 0; ++i)
      if (hyps[i]["object"] == truth) rank = static_cast<int>(i) + 1;
    if (rank < 0)
      EXPECT_EQ(row[1], "") << "step " << k << ": the true object is not among the hypotheses";
    else
      EXPECT_EQ(std::stoi(row[1]), rank) << "step " << k;
    const double error = std::strtod(row[3].c_str(), nullptr);
    if (rank == 1) {
      EXPECT_GE(error, 0.0);
      EXPECT_LE(error, 40.0);
    } else {
      EXPECT_EQ(error, 40.0) << "step " << k << ": a wrong top-1 has the bound (METHOD.md §11)";
    }
  }
  fs::remove_all(scratch);
}

TEST(ViewerPlotsExport, FigureReproducesThePdf) {
  const fs::path scratch = scratch_dir();
  ASSERT_EQ(render_plots(scratch, "first.pdf", 1).exit_code, 0);
  auto again = figure((scratch / "first.json").string() + " --out " + (scratch / "again.pdf").string());
  ASSERT_EQ(again.exit_code, 0) << again.output;
  // GL2PS stamps the creation time; everything else is the same.
  const std::regex date(R"(/CreationDate \([^)]*\))");
  EXPECT_EQ(std::regex_replace(read_text(scratch / "first.pdf"), date, ""),
            std::regex_replace(read_text(scratch / "again.pdf"), date, ""));
  EXPECT_EQ(read_text(scratch / "first.csv"), read_text(scratch / "again.csv"));
  // Without --out the recipe's own output type comes back.
  fs::remove(scratch / "first.pdf");
  auto plain = figure((scratch / "first.json").string());
  ASSERT_EQ(plain.exit_code, 0) << plain.output;
  EXPECT_TRUE(fs::exists(scratch / "first.pdf"));
  fs::remove_all(scratch);
}

TEST(ViewerPlotsExport, TheExportDialogMakesThePlotsPdfRecipe) {
  // Ctrl+E, choose the Plots panel and PDF, Export: the recipe the GUI renders in its child process.
  const fs::path scratch = scratch_dir();
  write_json(scratch / "export.script.json", nlohmann::json{{{"frames", 2}},
                                                            {{"key", "E"}, {"ctrl", true}},
                                                            {{"frames", 2}},
                                                            {{"click", "export.panel.plots"}},
                                                            {{"frames", 1}},
                                                            {{"click", "export.format.pdf"}},
                                                            {{"frames", 1}},
                                                            {{"click", "export.go"}},
                                                            {{"frames", 2}}});
  auto r = render(session_args(scratch) + " --step 3 --input " + (scratch / "export.script.json").string() +
                  " --out " + (scratch / "window.png").string());
  ASSERT_EQ(r.exit_code, 0) << r.output;
  const std::regex wrote(R"(export: wrote the recipe (\S+\.json))");
  std::smatch m;
  ASSERT_TRUE(std::regex_search(r.output, m, wrote)) << r.output;
  const fs::path recipe_path = m[1].str();
  const nlohmann::json recipe = read_json(recipe_path);
  EXPECT_EQ(recipe["panel"], "plots");
  EXPECT_EQ(recipe["output"], "pdf");
  EXPECT_EQ(recipe["step"], 3);
  auto rendered = figure(recipe_path.string());
  ASSERT_EQ(rendered.exit_code, 0) << rendered.output;
  fs::path pdf = recipe_path;
  pdf.replace_extension(".pdf");
  EXPECT_EQ(read_text(pdf).substr(0, 5), "%PDF-");
  EXPECT_TRUE(fs::exists(fs::path(pdf).replace_extension(".csv")));
  fs::remove_all(scratch);
}

TEST(ViewerPlotsExport, VectorOutputOfAnotherPanelIsRefused) {
  const fs::path scratch = scratch_dir();
  auto r =
      render(session_args(scratch) + " --step 0 --panel scene --out " + (scratch / "scene.pdf").string());
  EXPECT_EQ(r.exit_code, 2) << r.output;
  EXPECT_NE(r.output.find("plots panel"), std::string::npos) << r.output;
  auto svg =
      render(session_args(scratch) + " --step 0 --panel plots --out " + (scratch / "plots.svg").string());
  EXPECT_EQ(svg.exit_code, 2) << svg.output;
  EXPECT_NE(svg.output.find(".png, .pdf, .eps or .csv"), std::string::npos) << svg.output;
  EXPECT_FALSE(fs::exists(scratch / "scene.pdf"));
  fs::remove_all(scratch);
}

}  // namespace
}  // namespace haptoscope::viewer_test
