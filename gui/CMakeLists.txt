# markerlab_gui: the Qt 6 widgets and the VTK scene. The science comes from core only.
set(CMAKE_AUTOMOC ON)
# The figures' file names and what they need, without Qt: markerlab-cli links this alone.
add_library(markerlab_figure_files STATIC figure_files.cpp)
target_include_directories(markerlab_figure_files PUBLIC ${CMAKE_CURRENT_SOURCE_DIR}/..)
target_compile_options(markerlab_figure_files PRIVATE ${MARKERLAB_WARNINGS})

add_library(markerlab_gui STATIC
  vtk_view.cpp head_scene.cpp analysis_job.cpp main_window.cpp main_menus.cpp job_wiring.cpp
  actor_display.cpp set_display.cpp export_actions.cpp drop_handling.cpp recent_files.cpp
  head_png_dialog.cpp run_dialog.cpp current_selection.cpp glyph_legend.cpp set_solve_worker.cpp
  set_editor.cpp animation_view.cpp curve_chart.cpp curve_model.cpp shape_chart.cpp shape_model.cpp
  chart_export.cpp figures.cpp design_scene.cpp design_figure.cpp design_panel.cpp
  design_action.cpp latest_job_thread.cpp set_score_worker.cpp layout_edit_panel.cpp
  edited_set_display.cpp chart_view.cpp)
target_include_directories(markerlab_gui PUBLIC ${CMAKE_CURRENT_SOURCE_DIR}/..)
target_link_libraries(markerlab_gui PUBLIC markerlab_io markerlab_demo markerlab_figure_files Qt6::Widgets Qt6::OpenGLWidgets Qt6::Charts
  Qt6::Svg ${VTK_LIBRARIES})
target_compile_options(markerlab_gui PRIVATE ${MARKERLAB_WARNINGS})
target_compile_definitions(markerlab_gui PRIVATE MARKERLAB_GUI_VERSION="${PROJECT_VERSION}")
vtk_module_autoinit(TARGETS markerlab_gui MODULES ${VTK_LIBRARIES})

add_executable(markerlab main.cpp)
target_link_libraries(markerlab PRIVATE markerlab_gui)
target_compile_options(markerlab PRIVATE ${MARKERLAB_WARNINGS})
target_compile_definitions(markerlab PRIVATE MARKERLAB_VERSION="${PROJECT_VERSION}")
