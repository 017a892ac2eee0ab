#include <gtest/gtest.h>

#include <GL/gl.h>

#include <array>
#include <cstdint>
#include <cstdlib>
#include <vector>

#include "duet/input_error.h"
#include "duet/render/offscreen_context.h"

namespace {

using duet::InputError;
using duet::render::OffscreenContext;
using Rgba = std::array<std::uint8_t, 4>;

constexpr int kWidth = 64;
constexpr int kHeight = 48;
constexpr Rgba kClear = {0, 0, 255, 255};  // blue
constexpr Rgba kDrawn = {255, 0, 0, 255};  // red

// Pixel at column x, row y counted from the top, of a top-down RGBA8 image.
Rgba getPixel(const std::vector<std::uint8_t>& image, int x, int y) {
  const auto i = (static_cast<std::size_t>(y) * kWidth + static_cast<std::size_t>(x)) * 4;
  return {image[i], image[i + 1], image[i + 2], image[i + 3]};
}

// Fills the top-left quadrant: NDC x in [-1, 0], y in [0, 1] (GL's y points up).
void drawTopLeftQuad() {
  glColor3ub(kDrawn[0], kDrawn[1], kDrawn[2]);
  glBegin(GL_QUADS);
  glVertex2f(-1.0f, 0.0f);
  glVertex2f(0.0f, 0.0f);
  glVertex2f(0.0f, 1.0f);
  glVertex2f(-1.0f, 1.0f);
  glEnd();
}

TEST(RenderOffscreen, DrawsWithoutDisplayAndReadsTopDown) {
  unsetenv("DISPLAY");  // OSMesa must not need an X server
  OffscreenContext context(kWidth, kHeight);
  EXPECT_EQ(context.width(), kWidth);
  EXPECT_EQ(context.height(), kHeight);
  EXPECT_FALSE(context.glRenderer().empty());

  glViewport(0, 0, kWidth, kHeight);
  glClearColor(0.0f, 0.0f, 1.0f, 1.0f);
  glClear(GL_COLOR_BUFFER_BIT | GL_DEPTH_BUFFER_BIT);
  drawTopLeftQuad();
  ASSERT_EQ(glGetError(), static_cast<GLenum>(GL_NO_ERROR));

  const auto image = context.readPixelsTopDown();
  ASSERT_EQ(image.size(), static_cast<std::size_t>(kWidth * kHeight * 4));
  EXPECT_EQ(getPixel(image, 8, 6), kDrawn);      // inside the top-left quadrant
  EXPECT_EQ(getPixel(image, 60, 44), kClear);    // bottom-right
  EXPECT_EQ(getPixel(image, 8, 44), kClear);     // bottom-left: would be red if not flipped
  EXPECT_EQ(getPixel(image, 60, 6), kClear);     // top-right
  RecordProperty("gl_renderer", context.glRenderer());
}

TEST(RenderOffscreen, MovedContextKeepsRendering) {
  unsetenv("DISPLAY");
  OffscreenContext first(kWidth, kHeight);
  OffscreenContext context(std::move(first));
  context.makeCurrent();
  glClearColor(0.0f, 0.0f, 1.0f, 1.0f);
  glClear(GL_COLOR_BUFFER_BIT);
  EXPECT_EQ(getPixel(context.readPixelsTopDown(), 0, 0), kClear);
}

TEST(RenderOffscreen, BadSizesThrowInputError) {
  EXPECT_THROW(OffscreenContext(0, kHeight), InputError);
  EXPECT_THROW(OffscreenContext(-1, kHeight), InputError);
  EXPECT_THROW(OffscreenContext(OffscreenContext::kMaxSize + 1, kHeight), InputError);
  EXPECT_THROW(OffscreenContext(kWidth, 0), InputError);
  EXPECT_THROW(OffscreenContext(kWidth, OffscreenContext::kMaxSize + 1), InputError);
  try {
    OffscreenContext(0, kHeight);
    FAIL() << "width 0 did not throw";
  } catch (const InputError& e) {
    EXPECT_STREQ(e.what(), "--width: 0 is not in 1..7680");
  }
}

}  // namespace
