# facet_vtpi: the VTPI engine (Chapter 3): the QCQP over points, plane normals and offsets,
# its energy terms and constraint blocks, the Ipopt adapter (exact Hessians) and the Newton/SQP
# solvers with their KKT solvers. The applications live in src/planar and src/spaceframe.
file(GLOB FACET_VTPI_SOURCES CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/src/*.cpp)
add_library(facet_vtpi ${FACET_VTPI_SOURCES})
target_include_directories(facet_vtpi PUBLIC ${CMAKE_CURRENT_SOURCE_DIR}/include)
# MUMPS (sequential) directly, for the Newton path's KKT factorizations.
find_path(DMUMPS_INCLUDE_DIR dmumps_c.h REQUIRED)
find_library(DMUMPS_LIBRARY dmumps_seq REQUIRED)
target_include_directories(facet_vtpi PRIVATE ${DMUMPS_INCLUDE_DIR})
target_link_libraries(facet_vtpi PUBLIC facet_core PkgConfig::IPOPT PRIVATE ${DMUMPS_LIBRARY} facet_warnings)
# CHOLMOD (SuiteSparse), the supernodal Cholesky of the points-only Newton path (facet/vtpi/detail/augmented_cholesky.h),
# and its METIS interface (cholmod_metis) for the pivot order of the MUMPS KKT factorization.
find_path(CHOLMOD_INCLUDE_DIR cholmod.h PATH_SUFFIXES suitesparse REQUIRED)
find_library(CHOLMOD_LIBRARY cholmod REQUIRED)
find_library(SUITESPARSECONFIG_LIBRARY suitesparseconfig REQUIRED)
target_include_directories(facet_vtpi PRIVATE ${CHOLMOD_INCLUDE_DIR})
target_link_libraries(facet_vtpi PRIVATE ${CHOLMOD_LIBRARY} ${SUITESPARSECONFIG_LIBRARY})
