#pragma once
// In front of every file of a clang build (CMakeLists.txt): qpdf 11.3's
// JSON.hh does not compile with clang in C++20 (qpdf issue 942, fixed in
// 11.4: std::vector's destructor, constexpr in C++20, is instantiated while
// JSON is still incomplete). The toolkit never uses qpdf's JSON, so the
// header is skipped and the class only declared; the standard headers
// JSON.hh includes, which qpdf's other headers count on, come here instead.
#include <functional>
#include <list>
#include <map>
#include <memory>
#include <set>
#include <string>
#include <vector>

#define JSON_HH
class JSON;
