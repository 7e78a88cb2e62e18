// hps_png_stats: what a PNG shows, for the tests of hps_viewer and of the dendrogram
// pictures (python3 has no image library here). Reads the file with VTK's PNG reader and
// prints, one item a line:
//   size W H
//   background #rrggbb        the colour of the top-left pixel
//   foreground N              pixels of another colour
//   colours K                 distinct colours
//   #rrggbb COUNT             every colour with its pixel count, most frequent first
// Exit status: 0, or 2 with one line on stderr when the file is missing or not an RGB(A) PNG.
// Not installed: a test tool.

#include <vtkImageData.h>
#include <vtkPNGReader.h>
#include <vtkSmartPointer.h>

#include <algorithm>
#include <cstdint>
#include <cstdio>
#include <filesystem>
#include <map>
#include <string>
#include <utility>
#include <vector>

int
main(int argc, char** argv)
{
  if (argc != 2) {
    std::fprintf(stderr, "usage: %s IMAGE.png\n", argv[0]);
    return 1;
  }
  const std::string path = argv[1];
  std::error_code ec;
  if (!std::filesystem::is_regular_file(path, ec)) {
    std::fprintf(stderr, "[hps_png_stats] %s: no such file\n", path.c_str());
    return 2;
  }
  auto reader = vtkSmartPointer<vtkPNGReader>::New();
  if (!reader->CanReadFile(path.c_str())) {
    std::fprintf(stderr, "[hps_png_stats] %s: not a PNG file\n", path.c_str());
    return 2;
  }
  reader->SetFileName(path.c_str());
  reader->Update();
  vtkImageData* image = reader->GetOutput();
  int dims[3] = { 0, 0, 0 };
  image->GetDimensions(dims);
  const int channels = image->GetNumberOfScalarComponents();
  if (dims[0] <= 0 || dims[1] <= 0 || image->GetScalarType() != VTK_UNSIGNED_CHAR ||
      channels < 3) {
    std::fprintf(stderr, "[hps_png_stats] %s: not an 8-bit RGB image\n", path.c_str());
    return 2;
  }
  const auto* pixels = static_cast<const std::uint8_t*>(image->GetScalarPointer());
  const auto colour = [&](std::size_t i) {
    const std::uint8_t* p = pixels + i * static_cast<std::size_t>(channels);
    return (std::uint32_t{ p[0] } << 16) | (std::uint32_t{ p[1] } << 8) | p[2];
  };
  const std::size_t count =
      static_cast<std::size_t>(dims[0]) * static_cast<std::size_t>(dims[1]);
  std::map<std::uint32_t, std::size_t> histogram;
  for (std::size_t i = 0; i < count; ++i)
    ++histogram[colour(i)];
  // VTK's rows run bottom-up: the top-left pixel is the first of the last row.
  const std::uint32_t background = colour(static_cast<std::size_t>(dims[1] - 1) * dims[0]);
  std::vector<std::pair<std::uint32_t, std::size_t>> sorted(histogram.begin(), histogram.end());
  std::sort(sorted.begin(), sorted.end(), [](const auto& a, const auto& b) {
    return a.second != b.second ? a.second > b.second : a.first < b.first;
  });
  std::printf("size %d %d\nbackground #%06x\nforeground %zu\ncolours %zu\n", dims[0], dims[1],
              background, count - histogram[background], sorted.size());
  for (const auto& [rgb, n] : sorted)
    std::printf("#%06x %zu\n", rgb, n);
  return 0;
}
