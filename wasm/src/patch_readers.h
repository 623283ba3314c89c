// Readers for parametric inputs: the classic .bpt Bézier format and OBJ free-form NURBS.
#pragma once
#include <string>
#include <string_view>
#include <vector>

#include "byte_source.h"
#include "nurbs_surface.h"

namespace dp {

// .bpt: patch count, then per patch "du dv" and (du+1)(dv+1) control points "x y z".
std::vector<NurbsSurface> read_bpt(std::string_view text, const std::string& name);

// True when the OBJ text declares free-form geometry (a `cstype` statement); the source
// form reads it in slices of whole lines (a mesh OBJ may be hundreds of megabytes).
bool obj_has_freeform(std::string_view text);
bool obj_has_freeform(ByteSource& src);

// OBJ `cstype [rat] bspline|bezier`, `deg`, `surf`, `parm u|v`, `end`; `v x y z [w]`.
std::vector<NurbsSurface> read_obj_freeform(std::string_view text, const std::string& name);

}  // namespace dp
