# facet_vtpi: the VTPI engine (Chapter 3: QCQP over points, plane normals and offsets, solved by
# Ipopt with exact Hessians, or by a Newton/SQP path on the points-only form) and its
# applications: planarize (Chapter 4), dualize and TPI (Sections 3.1, 3.4), VSA panels and
# space frames (Section 3.4, Chapter 5).
file(GLOB FACET_VTPI_SOURCES CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/src/*.cpp)
add_library(facet_vtpi ${FACET_VTPI_SOURCES})
target_include_directories(facet_vtpi PUBLIC ${CMAKE_CURRENT_SOURCE_DIR}/include)
# MUMPS (sequential) directly, for the Newton path's KKT factorizations (newton.cpp).
find_path(DMUMPS_INCLUDE_DIR dmumps_c.h REQUIRED)
find_library(DMUMPS_LIBRARY dmumps_seq REQUIRED)
target_include_directories(facet_vtpi PRIVATE ${DMUMPS_INCLUDE_DIR})
target_link_libraries(facet_vtpi PUBLIC facet_core PkgConfig::IPOPT PRIVATE CGAL::CGAL ${DMUMPS_LIBRARY} facet_warnings)
