# Every apps/vote3deep_*.cpp is one installed app linked against the umbrella library and the
# private ones (training).
# Apps only parse arguments, call the library, print and exit.
file(GLOB VOTE3DEEP_APP_SOURCES CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/vote3deep_*.cpp)
foreach(src ${VOTE3DEEP_APP_SOURCES})
  get_filename_component(app ${src} NAME_WE)
  vote3deep_add_app(${app} SOURCES ${src}
                    LIBS pcl_vote3deep ${VOTE3DEEP_PRIVATE_MODULE_TARGETS} vote3deep_app_common
                         nlohmann_json::nlohmann_json)
endforeach()
