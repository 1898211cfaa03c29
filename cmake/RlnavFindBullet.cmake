# Finds Debian's double-precision Bullet and wraps the libraries rlnav uses in one IMPORTED target,
# rlnav::bullet. Debian's BulletConfig-float64.cmake lists BulletInverseDynamics-float64, which
# libbullet-dev does not ship, so it is not used. Installed with the package so that consumers of a
# static rlnav::env resolve the same target.
if(TARGET rlnav::bullet)
  return()
endif()

find_path(RLNAV_BULLET_INCLUDE_DIR btBulletDynamicsCommon.h PATH_SUFFIXES bullet REQUIRED)
foreach(lib LinearMath BulletCollision BulletDynamics)
  find_library(RLNAV_BULLET_${lib}_LIBRARY NAMES ${lib}-float64 REQUIRED)
endforeach()

add_library(rlnav::bullet INTERFACE IMPORTED)
set_target_properties(rlnav::bullet PROPERTIES
  INTERFACE_INCLUDE_DIRECTORIES "${RLNAV_BULLET_INCLUDE_DIR}"
  INTERFACE_COMPILE_DEFINITIONS "BT_USE_DOUBLE_PRECISION"
  # Dynamics depends on Collision, which depends on LinearMath: link order matters for static archives.
  INTERFACE_LINK_LIBRARIES
    "${RLNAV_BULLET_BulletDynamics_LIBRARY};${RLNAV_BULLET_BulletCollision_LIBRARY};${RLNAV_BULLET_LinearMath_LIBRARY}")

# Precision check: the headers are compiled with BT_USE_DOUBLE_PRECISION; a probe that calls
# non-inline functions taking btScalar links only if the libraries were built with the same precision
# (the mangled names differ between float and double).
if(NOT RLNAV_BULLET_PRECISION_OK)
  set(_probe_dir ${CMAKE_BINARY_DIR}/rlnav_bullet_probe)
  file(WRITE ${_probe_dir}/probe.cpp [=[
#include <btBulletDynamicsCommon.h>
static_assert(sizeof(btScalar) == sizeof(double), "Bullet headers are not in double precision");
int main() {
  btCylinderShapeZ shape(btVector3(0.1, 0.1, 0.05));
  btRigidBody::btRigidBodyConstructionInfo info(1.0, nullptr, &shape, btVector3(0, 0, 1));
  btRigidBody body(info);
  body.setDamping(btScalar(0.0), btScalar(0.0));
  body.setMassProps(btScalar(1.0), btVector3(1, 1, 1));
  return body.getLinearDamping() == btScalar(0.0) ? 0 : 1;
}
]=])
  try_compile(_bullet_ok ${_probe_dir}/build ${_probe_dir}/probe.cpp
    CMAKE_FLAGS "-DINCLUDE_DIRECTORIES=${RLNAV_BULLET_INCLUDE_DIR}"
    COMPILE_DEFINITIONS -DBT_USE_DOUBLE_PRECISION
    LINK_LIBRARIES ${RLNAV_BULLET_BulletDynamics_LIBRARY} ${RLNAV_BULLET_BulletCollision_LIBRARY}
                   ${RLNAV_BULLET_LinearMath_LIBRARY}
    OUTPUT_VARIABLE _bullet_out)
  if(NOT _bullet_ok)
    message(FATAL_ERROR
      "Bullet precision mismatch: headers compiled with BT_USE_DOUBLE_PRECISION do not link against "
      "${RLNAV_BULLET_BulletDynamics_LIBRARY}. Install Debian's libbullet-dev (it ships the -float64 "
      "libraries). Probe output:\n${_bullet_out}")
  endif()
  set(RLNAV_BULLET_PRECISION_OK TRUE CACHE INTERNAL "Bullet double-precision probe passed")
endif()
