# facet_spaceframe: dual-layer space frames with planar faces (Chapter 5): the dual layer by VTPI
# with the inter-layer constraints of Section 5.1, node merging, and the exact layer checks.
file(GLOB FACET_SPACEFRAME_SOURCES CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/src/*.cpp)
add_library(facet_spaceframe ${FACET_SPACEFRAME_SOURCES})
target_include_directories(facet_spaceframe PUBLIC ${CMAKE_CURRENT_SOURCE_DIR}/include)
target_link_libraries(facet_spaceframe PUBLIC facet_vtpi PRIVATE facet_planar CGAL::CGAL facet_warnings)
