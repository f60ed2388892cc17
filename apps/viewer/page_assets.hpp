#pragma once
// The viewer's own page template, style sheets and scripts (apps/viewer/*.html, *.css, *.js),
// compiled in at build time (apps/viewer/CMakeLists.txt) so that no program has to find them.

namespace arcik::viewer {

// The template of every page: markers @@TITLE@@, @@PANEL@@, /*@@CSS@@*/, /*@@THREE@@*/,
// /*@@ORBIT@@*/, /*@@COMMON@@*/, /*@@VIEWER@@*/, @@DATA@@.
extern const char* const kPageHtml;
extern const char* const kPageCss;       // the style of every page
extern const char* const kViewCommonJs;  // what the pages' scripts share (arcikView)
// A plan_scene result's page: its panel and script.
extern const char* const kScenePanelHtml;
extern const char* const kPageJs;
// A workspace map's page: its panel, extra style and script.
extern const char* const kMapPanelHtml;
extern const char* const kMapPageCss;
extern const char* const kMapPageJs;

}  // namespace arcik::viewer
