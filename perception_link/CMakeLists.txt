# perception_link/: what crosses between the control and the perception computer, and what runs
# on the perception computer.
#   wire/  the messages and their codec (standard library + CRC-32C only)
#   link/  UDP endpoints: authentication (libsodium), validation, replay window, clock offset,
#          the rings to and from the RT thread
#   vo/    visual odometry (OpenCV)                       } LEGATO_BUILD_PERCEPTION
#   aicp/  LIDAR registration, Auto-tuned ICP (PCL)       }
#   app/   legato-perception, the perception computer's program }
add_subdirectory(wire)
add_subdirectory(link)
if(LEGATO_BUILD_PERCEPTION)
  add_subdirectory(vo)
  add_subdirectory(aicp)
  add_subdirectory(app)
endif()
