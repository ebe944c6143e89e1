# firmware_core: one static library per stage folder (<stage>/include and <stage>/*.cc), each linking
# only the stages it may use, so a wrong include does not compile; glidepath_core combines them.

# The stage dependency table, the one place it is written (firmware_core/README.md shows it):
# "stage:the stages it may include and link". It follows the #include lines and has no cycle.
set(glidepath_core_stage_deps
  "base:"
  "devices:base"
  "profile:base"
  "arclength:base"
  "curve:base"
  "segment:base devices"
  "segment_queue:base segment"
  "interpolator:base devices segment segment_queue"
  "plan:arclength base curve profile segment"
  "planner:arclength base curve devices interpolator plan profile segment"
)

# The house rules, as compiler flags: warnings are errors; no exceptions, no RTTI.
add_library(glidepath_core_rules INTERFACE)
target_compile_options(glidepath_core_rules INTERFACE
  -Wall -Wextra -Wconversion -Wsign-conversion -Wshadow -Werror -fno-exceptions -fno-rtti)

file(GLOB stage_include_dirs LIST_DIRECTORIES true CONFIGURE_DEPENDS
     ${CMAKE_CURRENT_SOURCE_DIR}/*/include)
set(glidepath_core_stages "")
foreach(include_dir IN LISTS stage_include_dirs)
  get_filename_component(stage_dir ${include_dir} DIRECTORY)
  get_filename_component(stage ${stage_dir} NAME)
  file(GLOB stage_sources CONFIGURE_DEPENDS ${stage_dir}/*.cc)
  add_library(glidepath_core_${stage} STATIC ${stage_sources})
  target_include_directories(glidepath_core_${stage} PUBLIC ${include_dir})
  target_link_libraries(glidepath_core_${stage} PRIVATE glidepath_core_rules)
  target_compile_features(glidepath_core_${stage} PUBLIC cxx_std_17)
  list(APPEND glidepath_core_stages ${stage})
endforeach()

glidepath_link_stages(glidepath_core_ firmware_core "${glidepath_core_stages}" "${glidepath_core_stage_deps}")

# What everything else links: one archive, libglidepath_core.a, holding every stage's objects (the
# objects the stage libraries built, not a second compile), so that the bare-metal images link one
# archive and toolchain/size_report.sh measures it as before. It does not link the stage archives,
# which would put each object on the link line twice.
include(GNUInstallDirs)
add_library(glidepath_core STATIC)
add_library(glidepath::core ALIAS glidepath_core)
foreach(stage IN LISTS glidepath_core_stages)
  target_sources(glidepath_core PRIVATE $<TARGET_OBJECTS:glidepath_core_${stage}>)
  target_include_directories(glidepath_core PUBLIC $<BUILD_INTERFACE:${CMAKE_CURRENT_SOURCE_DIR}/${stage}/include>)
endforeach()
target_include_directories(glidepath_core INTERFACE $<INSTALL_INTERFACE:${CMAKE_INSTALL_INCLUDEDIR}>)
target_compile_features(glidepath_core PUBLIC cxx_std_17)
set_target_properties(glidepath_core PROPERTIES EXPORT_NAME core)

# The installed package (component `core`): the archive, every stage's headers in one include
# folder, and lib/cmake/glidepath, so that a firmware project writes
# find_package(glidepath REQUIRED COMPONENTS core) and links glidepath::core. The archive is
# compiled for this build's target, whose flags the package records (glidepath_CORE_TARGET_FLAGS)
# and checks against the consumer's system (firmware_core/README.md, "Taking the core in").
include(CMakePackageConfigHelpers)
install(TARGETS glidepath_core EXPORT glidepath_core_targets
        ARCHIVE DESTINATION ${CMAKE_INSTALL_LIBDIR} COMPONENT core)
foreach(stage IN LISTS glidepath_core_stages)
  install(DIRECTORY ${CMAKE_CURRENT_SOURCE_DIR}/${stage}/include/ DESTINATION ${CMAKE_INSTALL_INCLUDEDIR}
          COMPONENT core)
endforeach()
set(glidepath_package_dir ${CMAKE_INSTALL_LIBDIR}/cmake/glidepath)
install(EXPORT glidepath_core_targets NAMESPACE glidepath:: FILE glidepath-core-targets.cmake
        DESTINATION ${glidepath_package_dir} COMPONENT core)
string(TOUPPER "${CMAKE_BUILD_TYPE}" build_type_upper)
string(STRIP "${CMAKE_CXX_FLAGS} ${CMAKE_CXX_FLAGS_${build_type_upper}}" glidepath_core_target_flags)
configure_package_config_file(glidepath-config.cmake.in ${CMAKE_CURRENT_BINARY_DIR}/glidepath-config.cmake
                              INSTALL_DESTINATION ${glidepath_package_dir})
write_basic_package_version_file(${CMAKE_CURRENT_BINARY_DIR}/glidepath-config-version.cmake
                                 VERSION ${PROJECT_VERSION} COMPATIBILITY SameMinorVersion)
install(FILES ${CMAKE_CURRENT_BINARY_DIR}/glidepath-config.cmake ${CMAKE_CURRENT_BINARY_DIR}/glidepath-config-version.cmake
        DESTINATION ${glidepath_package_dir} COMPONENT core)
