#pragma once
#include <cairo.h>

#include <cstdint>
#include <vector>

#include "render/inks.hpp"
#include "render/scene.hpp"

namespace chromatag::render {

// Draws the scene on a context whose user unit is the millimetre: all boxes
// of one ink as one path (in order of the ink's first box), then the text.
// Paper is left unpainted: it is the paper.
void draw_scene(cairo_t* cr, const Scene& scene, const InkTable& inks);

// Collects a Cairo stream into memory.
cairo_status_t append_to_vector(void* closure, const unsigned char* data, unsigned int length);

}  // namespace chromatag::render
