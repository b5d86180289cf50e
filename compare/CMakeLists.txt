# granpen::compare: the harness. Reference force series (DEM runs, LIGGGHTS or CSV files), the
# paper's ratios D_MALT / D_TS / D_LB over the last 80 % of a series, power-law fits, the study
# runner and its reports (Markdown, CSV, JSON, self-contained HTML with gnuplot SVG plots).
granpen_add_library(compare
  DEPENDS granpen::core granpen::closedform granpen::slipline granpen::dem
  PUBLIC_LIBS nlohmann_json::nlohmann_json tomlplusplus::tomlplusplus)
