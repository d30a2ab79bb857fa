#pragma once
/// @file
/// The HTML report's files (apps/report/), embedded in the tools at build time
/// (apps/CMakeLists.txt writes report_assets.cc from them): no file is read at run time.
namespace grasp::io::report_assets {
extern const char* const kPage;           ///< report.html, with @TITLE@, @DATA@, @THREE@, @ORBIT@, @VIEWER@.
extern const char* const kThree;          ///< three.min.js (r111).
extern const char* const kOrbitControls;  ///< OrbitControls.js (r111).
extern const char* const kViewer;         ///< viewer.js.
}  // namespace grasp::io::report_assets
