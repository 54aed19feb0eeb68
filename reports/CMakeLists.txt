# The report model (data only) and its writers; no heavy dependencies.
add_library(cmgatlas_reports STATIC latex_text.cpp report_writers.cpp)
add_library(cmgatlas::reports ALIAS cmgatlas_reports)
target_include_directories(cmgatlas_reports PUBLIC ${PROJECT_SOURCE_DIR})
target_link_libraries(cmgatlas_reports PRIVATE cmgatlas::io)
