// The terrain stage's rasters (docs/terrain.md): reading ESRI ASCII grids and GeoTIFFs with GDAL
// (orientation, CRS and units, no-data, refusals), the resampling rule (bilinear and box filter),
// the Surface interpolant, and the example model sites/terrain/gully-fan.asc.
#include <gtest/gtest.h>

#include <cmath>
#include <cstdio>
#include <cstdlib>
#include <filesystem>
#include <fstream>
#include <iterator>
#include <limits>
#include <sstream>
#include <string>
#include <vector>

#include <cpl_conv.h>
#include <gdal.h>
#include <ogr_srs_api.h>

#include "pierflow/terrain/raster.hpp"
#include "report_scratch_dir.hpp"

namespace fs = std::filesystem;
namespace pt = pierflow::terrain;
using pierflow::report::test::ScratchDir;

namespace {

constexpr double kUsFoot = 1200.0 / 3937.0;

bool contains(const std::string& text, const std::string& part) {
  return text.find(part) != std::string::npos;
}

// The message of the RasterError that `f` throws; fails the test when it throws none.
template <class F>
std::string raster_error(F&& f) {
  try {
    f();
  } catch (const pt::RasterError& e) {
    return e.what();
  }
  ADD_FAILURE() << "no RasterError";
  return "";
}

std::string slurp(const fs::path& file) {
  std::ifstream in(file, std::ios::binary);
  return {std::istreambuf_iterator<char>(in), std::istreambuf_iterator<char>()};
}

// A GeoTIFF fixture written with GDAL's C API. `rows` are the file's rows in file order (the
// first is the top row of the file), each `nx` values. epsg 0: no CRS.
struct Tiff {
  std::size_t nx = 0, ny = 0;
  double gt[6] = {0, 1, 0, 0, 0, -1};
  int epsg = 0;
  std::string unit;
  bool has_nodata = false;
  double nodata = 0.0;
  std::vector<double> values;  // ny * nx, file order
};

// A 2 x 2 model in EPSG `epsg` with the geotransform `gt`, elevations 1 to 4.
Tiff two_by_two(int epsg, const std::array<double, 6>& gt) {
  Tiff t;
  t.nx = t.ny = 2;
  t.epsg = epsg;
  std::copy(gt.begin(), gt.end(), t.gt);
  t.values = {1, 2, 3, 4};
  return t;
}

void write_tiff(const fs::path& file, const Tiff& t) {
  GDALAllRegister();
  GDALDriverH driver = GDALGetDriverByName("GTiff");
  ASSERT_NE(driver, nullptr);
  GDALDatasetH ds = GDALCreate(driver, file.c_str(), static_cast<int>(t.nx), static_cast<int>(t.ny),
                               1, GDT_Float64, nullptr);
  ASSERT_NE(ds, nullptr);
  double gt[6];
  std::copy(std::begin(t.gt), std::end(t.gt), gt);
  ASSERT_EQ(GDALSetGeoTransform(ds, gt), CE_None);
  if (t.epsg != 0) {
    OGRSpatialReferenceH srs = OSRNewSpatialReference(nullptr);
    ASSERT_EQ(OSRImportFromEPSG(srs, t.epsg), OGRERR_NONE);
    char* wkt = nullptr;
    OSRExportToWkt(srs, &wkt);
    EXPECT_EQ(GDALSetProjection(ds, wkt), CE_None);
    CPLFree(wkt);
    OSRDestroySpatialReference(srs);
  }
  GDALRasterBandH band = GDALGetRasterBand(ds, 1);
  if (!t.unit.empty()) GDALSetRasterUnitType(band, t.unit.c_str());
  if (t.has_nodata) GDALSetRasterNoDataValue(band, t.nodata);
  std::vector<double> values = t.values;
  ASSERT_EQ(GDALRasterIO(band, GF_Write, 0, 0, static_cast<int>(t.nx), static_cast<int>(t.ny),
                         values.data(), static_cast<int>(t.nx), static_cast<int>(t.ny), GDT_Float64,
                         0, 0),
            CE_None);
  GDALClose(ds);
}

// An ESRI ASCII grid written as text: `rows` in file order (north first).
void write_asc(const fs::path& file, std::size_t nx, std::size_t ny, double xll, double yll,
               double cell, const std::vector<std::string>& values, const char* nodata = nullptr) {
  std::ofstream out(file);
  out << "ncols " << nx << "\nnrows " << ny << "\n";
  char line[128];
  std::snprintf(line, sizeof line, "xllcorner %.17g\nyllcorner %.17g\ncellsize %.17g\n", xll, yll,
                cell);
  out << line;
  if (nodata != nullptr) out << "NODATA_value " << nodata << "\n";
  for (std::size_t r = 0; r < ny; ++r) {
    for (std::size_t i = 0; i < nx; ++i) out << (i ? " " : "") << values[r * nx + i];
    out << "\n";
  }
}

std::string g17(double v) {
  char s[64];
  std::snprintf(s, sizeof s, "%.17g", v);
  return s;
}

// The plane of the ASCII-grid tests, in map metres.
constexpr double kXll = 500000.0, kYll = 3300000.0, kCell = 2.0;
constexpr std::size_t kNx = 30, kNy = 20;
double plane(double x, double y) {
  return 1200.0 + 0.15 * (x - kXll) - 0.08 * (y - kYll);
}
double centre_x(std::size_t i) {
  return kXll + (i + 0.5) * kCell;
}
double centre_y_from_south(std::size_t j) {
  return kYll + (j + 0.5) * kCell;
}

fs::path write_plane_asc(const ScratchDir& dir) {
  std::vector<std::string> values;
  for (std::size_t r = 0; r < kNy; ++r) {
    for (std::size_t i = 0; i < kNx; ++i) {
      values.push_back(g17(plane(centre_x(i), centre_y_from_south(kNy - 1 - r))));
    }
  }
  const fs::path file = dir / "plane.asc";
  write_asc(file, kNx, kNy, kXll, kYll, kCell, values);
  return file;
}

}  // namespace

TEST(TerrainRaster, AsciiGridOfAPlaneIsReadBackExactly) {
  ScratchDir dir;
  const pt::Raster r = pt::read_raster(write_plane_asc(dir));
  EXPECT_EQ(r.driver, "AAIGrid");
  EXPECT_EQ(r.crs, "");  // no .prj: no CRS, metres assumed
  EXPECT_EQ(r.horizontal_to_m, 1.0);
  EXPECT_EQ(r.vertical_to_m, 1.0);
  ASSERT_EQ(r.nx, kNx);
  ASSERT_EQ(r.ny, kNy);
  EXPECT_EQ(r.x0_m, kXll);
  EXPECT_EQ(r.y0_m, kYll);
  EXPECT_EQ(r.cell_x_m, kCell);
  EXPECT_EQ(r.cell_y_m, kCell);
  EXPECT_EQ(r.x1_m(), kXll + kNx * kCell);
  EXPECT_EQ(r.y1_m(), kYll + kNy * kCell);
  ASSERT_EQ(r.z_m.size(), kNx * kNy);
  for (std::size_t j = 0; j < kNy; ++j) {
    for (std::size_t i = 0; i < kNx; ++i) {
      // Exactly the double written (%.17g): read as Float64, not the grid's default Float32.
      EXPECT_EQ(r.z_m[j * kNx + i], plane(centre_x(i), centre_y_from_south(j))) << i << "," << j;
      EXPECT_EQ(r.valid[j * kNx + i], 1);
    }
  }
}

TEST(TerrainRaster, BothResamplingRulesAreExactOnAPlane) {
  ScratchDir dir;
  const pt::Raster r = pt::read_raster(write_plane_asc(dir));
  // Windows off the cell lattice, one touching the raster's first cell centres.
  const pt::Window windows[] = {{kXll + 1.0, kXll + 59.0, kYll + 1.0, kYll + 39.0},
                                {kXll + 3.3, kXll + 51.7, kYll + 4.1, kYll + 33.9}};
  for (const pt::Window& w : windows) {
    for (double spacing : {0.7, 2.0, 2.5, 4.0, 6.3}) {  // bilinear (<= 2 m cell), box filter
      const pt::Surface s = pt::resample(r, w, spacing);
      const auto nx =
          static_cast<std::size_t>(std::floor((w.x_max_m - w.x_min_m) / spacing + 1e-9)) + 1;
      const auto ny =
          static_cast<std::size_t>(std::floor((w.y_max_m - w.y_min_m) / spacing + 1e-9)) + 1;
      ASSERT_EQ(s.nx, nx);
      ASSERT_EQ(s.ny, ny);
      EXPECT_LE(w.x_min_m + (s.nx - 1) * spacing, w.x_max_m + 1e-9);
      for (std::size_t j = 0; j < s.ny; ++j) {
        for (std::size_t i = 0; i < s.nx; ++i) {
          const double x = w.x_min_m + i * spacing, y = w.y_min_m + j * spacing;
          ASSERT_NEAR(s.node(i, j), plane(x, y), 1e-9) << spacing << " " << i << "," << j;
        }
      }
    }
  }
}

TEST(TerrainRaster, SurfaceInterpolatesClampsAndHasItsExtremes) {
  ScratchDir dir;
  const pt::Raster r = pt::read_raster(write_plane_asc(dir));
  const pt::Window w{kXll + 2.0, kXll + 40.0, kYll + 2.0, kYll + 30.0};
  const pt::Surface s = pt::resample(r, w, 3.0);  // nodes up to x + 36, y + 27
  for (double x : {kXll + 2.0, kXll + 7.3, kXll + 37.9}) {
    for (double y : {kYll + 2.0, kYll + 11.1, kYll + 28.4}) {
      const double xc = std::min(x, kXll + 38.0), yc = std::min(y, kYll + 29.0);
      EXPECT_NEAR(s.elevation(x, y), plane(xc, yc), 1e-9) << x << "," << y;
      const auto g = s.gradient(x, y);
      EXPECT_NEAR(g[0], x <= kXll + 38.0 ? 0.15 : 0.0, 1e-9);
      EXPECT_NEAR(g[1], -0.08, 1e-9);
    }
  }
  // Past the last node (x + 38 m, y + 29 m): the elevation and gradient at the nearest node.
  EXPECT_NEAR(s.elevation(kXll + 100.0, kYll - 50.0), plane(kXll + 38.0, kYll + 2.0), 1e-9);
  EXPECT_NEAR(s.gradient(kXll + 100.0, kYll + 10.0)[0], 0.15, 1e-9);
  EXPECT_NEAR(s.min_z(), plane(kXll + 2.0, kYll + 29.0), 1e-9);
  EXPECT_NEAR(s.max_z(), plane(kXll + 38.0, kYll + 2.0), 1e-9);
}

TEST(TerrainRaster, NorthUpGeoTiffInUtmHasItsNorthRowLast) {
  ScratchDir dir;
  Tiff t;
  t.nx = 4;
  t.ny = 3;
  t.epsg = 32633;  // WGS 84 / UTM zone 33N, metres
  const double gt[6] = {350000.0, 10.0, 0.0, 5600000.0, 0.0, -10.0};
  std::copy(std::begin(gt), std::end(gt), t.gt);
  for (std::size_t row = 0; row < t.ny; ++row) {  // file row 0 (north) highest
    for (std::size_t i = 0; i < t.nx; ++i) t.values.push_back(300.0 - 10.0 * row + i);
  }
  write_tiff(dir / "utm.tif", t);
  const pt::Raster r = pt::read_raster(dir / "utm.tif");
  EXPECT_EQ(r.driver, "GTiff");
  EXPECT_TRUE(contains(r.crs, "UTM zone 33N")) << r.crs;
  EXPECT_EQ(r.horizontal_unit, "metre");
  EXPECT_EQ(r.horizontal_to_m, 1.0);
  EXPECT_EQ(r.x0_m, 350000.0);
  EXPECT_EQ(r.y0_m, 5600000.0 - 30.0);  // the south-west corner
  EXPECT_EQ(r.y1_m(), 5600000.0);
  EXPECT_EQ(r.cell_x_m, 10.0);
  EXPECT_EQ(r.cell_y_m, 10.0);
  ASSERT_EQ(r.nx, 4u);
  ASSERT_EQ(r.ny, 3u);
  for (std::size_t i = 0; i < 4; ++i) {
    EXPECT_EQ(r.z_m[0 * 4 + i], 280.0 + i);  // row j = 0: the south row
    EXPECT_EQ(r.z_m[1 * 4 + i], 290.0 + i);
    EXPECT_EQ(r.z_m[2 * 4 + i], 300.0 + i);  // the north row
  }
}

TEST(TerrainRaster, SouthUpGeoTiffIsReadAsItIs) {
  ScratchDir dir;
  Tiff t;
  t.nx = 2;
  t.ny = 3;
  t.epsg = 32633;
  const double gt[6] = {350000.0, 5.0, 0.0, 5599970.0, 0.0, 5.0};  // first row the south row
  std::copy(std::begin(gt), std::end(gt), t.gt);
  t.values = {1, 2, 3, 4, 5, 6};
  write_tiff(dir / "south-up.tif", t);
  const pt::Raster r = pt::read_raster(dir / "south-up.tif");
  EXPECT_EQ(r.y0_m, 5599970.0);
  EXPECT_EQ(r.y1_m(), 5599985.0);
  EXPECT_EQ(r.cell_y_m, 5.0);
  EXPECT_EQ(r.z_m, (std::vector<double>{1, 2, 3, 4, 5, 6}));
}

TEST(TerrainRaster, FeetCrsConvertsCoordinatesAndElevations) {
  ScratchDir dir;
  Tiff t;
  t.nx = 3;
  t.ny = 2;
  t.epsg = 2227;  // NAD83 / California zone 3 (ftUS)
  const double gt[6] = {6000000.0, 3.0, 0.0, 2100000.0, 0.0, -3.0};
  std::copy(std::begin(gt), std::end(gt), t.gt);
  t.values = {110, 111, 112, 100, 101, 102};
  write_tiff(dir / "ftus.tif", t);  // no unit on the band: the CRS's US survey feet
  const pt::Raster r = pt::read_raster(dir / "ftus.tif");
  EXPECT_EQ(r.horizontal_unit, "US survey foot");
  EXPECT_NEAR(r.horizontal_to_m, kUsFoot, 1e-15);
  EXPECT_EQ(r.vertical_unit, "");
  EXPECT_NEAR(r.vertical_to_m, kUsFoot, 1e-15);
  EXPECT_NEAR(r.x0_m, 6000000.0 * kUsFoot, 1e-6);
  EXPECT_NEAR(r.y0_m, (2100000.0 - 6.0) * kUsFoot, 1e-6);
  EXPECT_NEAR(r.cell_x_m, 3.0 * kUsFoot, 1e-12);
  EXPECT_NEAR(r.cell_y_m, 3.0 * kUsFoot, 1e-12);
  EXPECT_NEAR(r.z_m[0], 100.0 * kUsFoot, 1e-12);  // south-west cell
  EXPECT_NEAR(r.z_m[5], 112.0 * kUsFoot, 1e-12);  // north-east cell

  // Elevations in international feet and in metres on the same CRS.
  t.unit = "ft";
  write_tiff(dir / "ft.tif", t);
  const pt::Raster ft = pt::read_raster(dir / "ft.tif");
  EXPECT_EQ(ft.vertical_unit, "ft");
  EXPECT_EQ(ft.vertical_to_m, 0.3048);
  EXPECT_NEAR(ft.z_m[0], 100.0 * 0.3048, 1e-12);
  EXPECT_NEAR(ft.x0_m, 6000000.0 * kUsFoot, 1e-6);
  t.unit = "metre";
  write_tiff(dir / "m.tif", t);
  EXPECT_EQ(pt::read_raster(dir / "m.tif").z_m[0], 100.0);

  t.unit = "furlong";
  write_tiff(dir / "furlong.tif", t);
  EXPECT_TRUE(contains(raster_error([&] { pt::read_raster(dir / "furlong.tif"); }), "furlong"));
}

TEST(TerrainRaster, GeographicCrsIsRefused) {
  ScratchDir dir;
  write_tiff(dir / "wgs84.tif", two_by_two(4326, {99.0, 0.001, 0.0, 30.0, 0.0, -0.001}));
  const std::string message = raster_error([&] { pt::read_raster(dir / "wgs84.tif"); });
  EXPECT_TRUE(contains(message, "a geographic CRS (degrees) cannot be meshed")) << message;
  EXPECT_TRUE(contains(message, "reproject the model to a projected CRS in metres")) << message;
}

TEST(TerrainRaster, RotatedGeotransformIsRefused) {
  ScratchDir dir;
  write_tiff(dir / "rotated.tif", two_by_two(32633, {350000.0, 10.0, 0.5, 5600000.0, 0.0, -10.0}));
  EXPECT_TRUE(contains(raster_error([&] { pt::read_raster(dir / "rotated.tif"); }), "rotated"));
}

TEST(TerrainRaster, UnreadableFileIsRefusedWithGdalsMessageAndNothingOnStderr) {
  ScratchDir dir;
  {
    std::ofstream out(dir / "garbage.tif", std::ios::binary);
    for (int k = 0; k < 4096; ++k) out.put(static_cast<char>((k * 7919 + 13) % 251));
  }
  testing::internal::CaptureStderr();
  const std::string message = raster_error([&] { pt::read_raster(dir / "garbage.tif"); });
  const std::string printed = testing::internal::GetCapturedStderr();
  EXPECT_TRUE(contains(message, "GDAL cannot open it as a raster: ")) << message;
  EXPECT_TRUE(contains(message, "not recognized as a supported file format")) << message;
  EXPECT_EQ(printed, "");

  const std::string missing = raster_error([&] { pt::read_raster(dir / "absent.tif"); });
  EXPECT_TRUE(contains(missing, "GDAL cannot open it as a raster: ")) << missing;
}

TEST(TerrainRaster, NoDataUnderTheWindowIsRefusedNamingTheNodeAndTheCell) {
  ScratchDir dir;
  // 10 x 8 cells of 1 m; the no-data cell is column 6, row 2 from the north (0-based): its
  // centre is at x = 500006.5, y = 3300000 + 8 - 2.5 = 3300005.5.
  std::vector<std::string> values(80, "100.5");
  values[2 * 10 + 6] = "-9999";
  write_asc(dir / "hole.asc", 10, 8, 500000.0, 3300000.0, 1.0, values, "-9999");
  // and a NaN cell in a GeoTIFF
  Tiff t;
  t.nx = t.ny = 3;
  t.epsg = 32633;
  const double gt[6] = {0.0, 1.0, 0.0, 3.0, 0.0, -1.0};
  std::copy(std::begin(gt), std::end(gt), t.gt);
  t.values = {1, 2, 3, 4, std::numeric_limits<double>::quiet_NaN(), 6, 7, 8, 9};
  write_tiff(dir / "nan.tif", t);

  const pt::Raster r = pt::read_raster(dir / "hole.asc");
  const std::size_t j = 8 - 1 - 2;  // row from the south
  EXPECT_EQ(r.valid[j * 10 + 6], 0);
  EXPECT_TRUE(std::isnan(r.z_m[j * 10 + 6]));
  std::size_t valid = 0;
  for (unsigned char v : r.valid) valid += v;
  EXPECT_EQ(valid, 79u);
  EXPECT_EQ(pt::read_raster(dir / "nan.tif").valid,
            (std::vector<unsigned char>{1, 1, 1, 1, 0, 1, 1, 1, 1}));

  // Bilinear: the node at (500006, 3300005) takes the cells with centres x 500005.5 and 500006.5.
  const std::string message = raster_error([&] {
    pt::resample(r, {500000.5, 500008.5, 3300000.5, 3300007.5}, 0.5);
  });
  EXPECT_TRUE(contains(message, "column 6, row 2")) << message;
  EXPECT_TRUE(contains(message, "x = 500006.500 m, y = 3300005.500 m")) << message;  // the cell
  EXPECT_TRUE(contains(message, "node at x = 500006.000 m, y = 3300005.000 m")) << message;
  // A window clear of the cell (its east edge on the centres west of it) is resampled.
  const pt::Surface s = pt::resample(r, {500000.5, 500005.5, 3300000.5, 3300007.5}, 0.5);
  EXPECT_EQ(s.max_z(), 100.5);
  EXPECT_EQ(s.min_z(), 100.5);
  // The box filter reaches the cell from a node at x = 500005, where the bilinear rule does not.
  const pt::Window reach{500001.0, 500005.0, 3300000.5, 3300007.5};
  EXPECT_NO_THROW(pt::resample(r, reach, 1.0));
  EXPECT_TRUE(contains(raster_error([&] { pt::resample(r, reach, 2.0); }), "column 6, row 2"));
}

TEST(TerrainRaster, WindowPastTheEastEdgeIsRefusedSayingBy) {
  ScratchDir dir;
  const pt::Raster r = pt::read_raster(write_plane_asc(dir));
  // Cell centres from x + 1 to x + 59 m, y + 1 to y + 39 m.
  const std::string message = raster_error([&] {
    pt::resample(r, {kXll + 10.0, kXll + 61.5, kYll + 1.0, kYll + 39.0}, 1.0);
  });
  EXPECT_TRUE(contains(message, "east edge (x = 500061.500 m) lies 2.500 m east")) << message;
  EXPECT_FALSE(contains(message, "west")) << message;
  EXPECT_FALSE(contains(message, "north")) << message;
  EXPECT_FALSE(contains(message, "south")) << message;
  const std::string corner = raster_error([&] {
    pt::resample(r, {kXll + 0.5, kXll + 20.0, kYll + 1.0, kYll + 40.0}, 1.0);
  });
  EXPECT_TRUE(contains(corner, "west edge (x = 500000.500 m) lies 0.500 m west")) << corner;
  EXPECT_TRUE(contains(corner, "north edge (y = 3300040.000 m) lies 1.000 m north")) << corner;
  // On the outermost centres exactly: accepted.
  EXPECT_NO_THROW(pt::resample(r, {kXll + 1.0, kXll + 59.0, kYll + 1.0, kYll + 39.0}, 1.0));
}

TEST(TerrainRaster, BoxFilterAveragesACheckerboardAtTwoCells) {
  ScratchDir dir;
  const std::size_t n = 16;
  std::vector<std::string> values;
  for (std::size_t r = 0; r < n; ++r) {
    for (std::size_t i = 0; i < n; ++i) values.push_back((r + i) % 2 ? "20" : "10");
  }
  write_asc(dir / "checker.asc", n, n, 0.0, 0.0, 1.0, values);
  const pt::Raster r = pt::read_raster(dir / "checker.asc");
  // Nodes on cell centres, on cell corners and in between, 2 cells apart: every one the mean.
  for (double origin : {2.5, 3.0, 2.8}) {
    const pt::Surface s = pt::resample(r, {origin, origin + 10.0, origin, origin + 10.0}, 2.0);
    ASSERT_EQ(s.nx, 6u);
    for (double z : s.z_m) ASSERT_NEAR(z, 15.0, 1e-12) << origin;
  }
  // At one cell the rule is bilinear: a node on a cell centre takes that cell's value.
  const pt::Surface fine = pt::resample(r, {2.5, 12.5, 2.5, 12.5}, 1.0);
  EXPECT_EQ(fine.node(0, 0), 20.0);  // centre (2.5, 2.5): column 2, file row 13
  EXPECT_EQ(fine.node(1, 0), 10.0);
}

TEST(TerrainRaster, ExampleModelIsItsScriptsOutput) {
  ScratchDir dir;
  const fs::path site = fs::path(PIERFLOW_SOURCE_DIR) / "sites/terrain";
  const std::string command =
      "sh '" + (site / "make-gully-dem.sh").string() + "' '" + dir.path().string() + "'";
  ASSERT_EQ(std::system(command.c_str()), 0) << command;
  EXPECT_EQ(dir.entries(), (std::vector<std::string>{"gully-fan.asc", "gully-fan.prj"}));
  const std::string made = slurp(dir / "gully-fan.asc");
  ASSERT_FALSE(made.empty());
  EXPECT_TRUE(made == slurp(site / "gully-fan.asc")) << "rerun sites/terrain/make-gully-dem.sh";
  EXPECT_EQ(slurp(dir / "gully-fan.prj"), slurp(site / "gully-fan.prj"));
}

TEST(TerrainRaster, ExampleModelHasItsDocumentedGeometry) {
  const fs::path site = fs::path(PIERFLOW_SOURCE_DIR) / "sites/terrain";
  const pt::Raster r = pt::read_raster(site / "gully-fan.asc");
  EXPECT_EQ(r.driver, "AAIGrid");
  EXPECT_TRUE(contains(r.crs, "UTM") && contains(r.crs, "47")) << r.crs;  // from the .prj
  EXPECT_EQ(r.horizontal_to_m, 1.0);
  EXPECT_EQ(r.vertical_to_m, 1.0);
  EXPECT_EQ(r.nx, 200u);
  EXPECT_EQ(r.ny, 120u);
  EXPECT_EQ(r.x0_m, 500000.0);
  EXPECT_EQ(r.y0_m, 3300000.0);
  EXPECT_EQ(r.x1_m(), 500200.0);
  EXPECT_EQ(r.y1_m(), 3300120.0);
  EXPECT_EQ(r.cell_x_m, 1.0);
  double lo = 1e300, hi = -1e300;
  for (std::size_t k = 0; k < r.z_m.size(); ++k) {
    ASSERT_EQ(r.valid[k], 1);
    lo = std::min(lo, r.z_m[k]);
    hi = std::max(hi, r.z_m[k]);
  }
  EXPECT_EQ(lo, 1845.835);  // the thalweg at the toe, cell centre u = 199.5
  EXPECT_EQ(hi, 1891.060);  // the hillside's top corners, u = 0.5, r = 59.5
  // Every cell is the script's formula at its centre, to the mm it is written to.
  for (std::size_t j = 0; j < r.ny; ++j) {
    for (std::size_t i = 0; i < r.nx; ++i) {
      const double u = i + 0.5, v = j + 0.5 - 60.0, d = std::abs(v);
      const double thalweg = u <= 140 ? 1850 + 0.23 * (140 - u) : 1850 - 0.07 * (u - 140);
      const double hill = 1856 + 0.23 * (140 - u) + 0.05 * d;
      const double fan = 1854.5 - 0.09 * std::hypot(u - 140, v);
      const double channel = thalweg + std::max(0.0, d - 4) / 1.5;
      ASSERT_NEAR(r.z_m[j * r.nx + i], std::min(std::max(hill, fan), channel), 5.0001e-4)
          << u << "," << v;
    }
  }

  // The pier's site: the channel floor at (500175, 3300060), 1847.55 m, 3.8 m under the fan.
  const pt::Surface s = pt::resample(r, {500150.0, 500198.0, 3300030.0, 3300090.0}, 2.0);
  EXPECT_NEAR(s.elevation(500175.0, 3300060.0), 1847.55, 1e-3);
  EXPECT_NEAR(s.elevation(500175.0, 3300090.0), 1854.5 - 0.09 * std::hypot(35.0, 30.0), 0.05);
  const auto g = s.gradient(500175.0, 3300060.0);
  EXPECT_NEAR(g[0], -0.07, 1e-3);  // the fan's bed, 4 degrees down to the east
  EXPECT_NEAR(g[1], 0.0, 1e-3);
}
