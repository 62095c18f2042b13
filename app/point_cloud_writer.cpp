#include "app/point_cloud_writer.hpp"

#include <cstdio>
#include <filesystem>
#include <fstream>

namespace haptoscope::app {

Status write_point_cloud(const std::string& path, const std::string& format, const PointCloudExport& cloud) {
  // Write aside, then rename: a failed export never leaves half a file under the requested name.
  const std::string tmp = path + ".tmp";
  {
    std::ofstream out(tmp);
    if (!out) return make_error(path, "", "cannot write here");
    const std::size_t n = cloud.points.size();
    if (format == "ply") {
      out << "ply\nformat ascii 1.0\ncomment Haptoscope contact cloud\nelement vertex " << n
          << "\nproperty float x\nproperty float y\nproperty float z\nproperty int step\nend_header\n";
    } else {
      out << "# .PCD v0.7 - Haptoscope contact cloud\nVERSION 0.7\nFIELDS x y z step\nSIZE 4 4 4 4\n"
             "TYPE F F F I\nCOUNT 1 1 1 1\nWIDTH "
          << n << "\nHEIGHT 1\nVIEWPOINT 0 0 0 1 0 0 0\nPOINTS " << n << "\nDATA ascii\n";
    }
    char line[128];
    for (std::size_t i = 0; i < n; ++i) {
      const auto& p = cloud.points[i];
      std::snprintf(line, sizeof line, "%.6f %.6f %.6f %d\n", p.x(), p.y(), p.z(), cloud.step[i]);
      out << line;
    }
    if (!out.flush()) return make_error(path, "", "write failed (disk full?)");
  }
  std::error_code ec;
  std::filesystem::rename(tmp, path, ec);
  if (ec) return make_error(path, "", "cannot rename the written file into place: " + ec.message());
  return ok_status();
}

}  // namespace haptoscope::app
