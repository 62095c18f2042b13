#include "widgets/png_writer.hpp"

#include <vtkImageData.h>
#include <vtkNew.h>
#include <vtkPNGWriter.h>

#include <filesystem>

namespace haptoscope::widgets {

Status write_png(const std::string& path, int width, int height, std::span<const std::uint8_t> rgba) {
  if (width <= 0 || height <= 0 || rgba.size() != static_cast<std::size_t>(width) * height * 4)
    return Error{path + ": PNG: expected " + std::to_string(width) + "x" + std::to_string(height) +
                 " RGBA pixels"};
  vtkNew<vtkImageData> image;
  image->SetDimensions(width, height, 1);
  image->AllocateScalars(VTK_UNSIGNED_CHAR, 3);
  auto* out = static_cast<std::uint8_t*>(image->GetScalarPointer());
  for (int y = 0; y < height; ++y)  // VTK images start at the bottom row
    for (int x = 0; x < width; ++x) {
      const std::size_t src = (static_cast<std::size_t>(height - 1 - y) * width + x) * 4;
      const std::size_t dst = (static_cast<std::size_t>(y) * width + x) * 3;
      out[dst] = rgba[src];
      out[dst + 1] = rgba[src + 1];
      out[dst + 2] = rgba[src + 2];
    }
  const std::filesystem::path parent = std::filesystem::path(path).parent_path();
  std::error_code ec;
  if (!parent.empty()) std::filesystem::create_directories(parent, ec);
  vtkNew<vtkPNGWriter> writer;
  writer->SetFileName(path.c_str());
  writer->SetInputData(image);
  writer->Write();
  if (writer->GetErrorCode() != 0 || !std::filesystem::exists(path))
    return Error{path + ": cannot write the PNG (directory missing or not writable?)"};
  return ok_status();
}

}  // namespace haptoscope::widgets
