// host/products/: each product on its own, from a resolved environment, as host/batch/bake.cpp runs them: the files
// it returns exist and are the ones it wrote, its manifest section holds what the reader needs, and its warnings and
// timings come back with it. The whole job's manifest: tests/batch_test.cpp and tests/cli_test.cpp.
#include <gtest/gtest.h>

#include <filesystem>

#include "batch/manifest.h"
#include "products/cdf_product.h"
#include "products/dfg_product.h"
#include "products/gltf_light_product.h"
#include "products/irradiance_product.h"
#include "products/specular_product.h"
#include "test_support.h"

using namespace envbake;
using namespace envbake::test;
namespace fs = std::filesystem;

namespace {

struct Fixture {
  Job job;
  Environment env;
  fs::path dir;
  ProductContext cx() const { return ProductContext{runtime(), job, env, dir, {}}; }
};

Fixture smallJob(const std::string& name) {
  Fixture f;
  f.job.name = name;
  f.job.input.path = dataMap("pedestrian_overpass_512.hdr");
  f.job.cube_size = 16;
  f.job.formats = {OutputFormat{}};
  f.env = resolveEnvironment(nullptr, f.job.input, 0, f.job.cube_size);
  f.dir = scratchFolder(name);
  return f;
}

void expectWritten(const Fixture& f, const ProductResult& r, Product product) {
  ASSERT_FALSE(r.files.empty()) << name(product);
  for (const ManifestFile& m : r.files) {
    EXPECT_EQ(m.product, product) << m.path;
    EXPECT_TRUE(fs::is_regular_file(f.dir / m.path)) << m.path;
    EXPECT_EQ(manifestFile(m.json).path, m.path);  // the entry reads back to itself
  }
  EXPECT_FALSE(r.timings_ms.empty()) << name(product);  // the glTF light too: its PNG faces take a share of a bake
}

}  // namespace

TEST(Products, EachRunsAloneAndReturnsItsFilesSectionAndTimings) {
  const Fixture f = smallJob("products_alone");
  const SpecularProduct sp = bakeSpecularProduct(f.cx());
  expectWritten(f, sp.result, Product::Specular);
  EXPECT_EQ(sp.result.files.size(), 6u * 2);  // levels 16 and 8 (min_face_size 8), six EXR faces each
  EXPECT_EQ(sp.result.section["levels"].size(), 2u);
  EXPECT_EQ(sp.result.section["cube_size"]["face_size"], 16);

  const IrradianceProduct ir = bakeIrradianceProduct(f.cx(), &sp.source);
  expectWritten(f, ir.result, Product::Irradiance);
  EXPECT_TRUE(ir.baked.shared_preparation);
  EXPECT_EQ(ir.result.section["cube_size"], 32);
  EXPECT_EQ(ir.result.section["sh9"]["irradiance"].size(), 9u);

  const DfgProduct dfg = bakeDfgProduct(f.cx());
  expectWritten(f, dfg.result, Product::Dfg);
  EXPECT_EQ(dfg.result.section["size"], 128);

  const ProductResult cdf = bakeCdfProduct(f.cx());
  expectWritten(f, cdf, Product::Cdf);
  EXPECT_EQ(cdf.section["width"], 512);

  const ProductResult light = bakeGltfLightProduct(f.cx(), ir.baked.irradiance, sp.chain);
  expectWritten(f, light, Product::GltfLight);
  EXPECT_TRUE(light.section.is_null());  // no section of its own
}

TEST(Products, TheGltfLightNeedsNoFaceFiles) {
  Fixture f = smallJob("products_no_faces");
  OutputFormat strip;
  strip.layout = OutputLayout::Strip;
  f.job.formats = {strip};
  const SpecularProduct sp = bakeSpecularProduct(f.cx());
  const ProductResult light = bakeGltfLightProduct(f.cx(), Sh9{}, sp.chain);
  expectWritten(f, light, Product::GltfLight);
  EXPECT_EQ(light.files.size(), 6u * 2 + 1);  // its own PNG faces of levels 16 and 8, and the document
  for (const std::string& w : light.warnings) EXPECT_NE(w.find("clip"), std::string::npos) << w;  // the sun's texels
}
