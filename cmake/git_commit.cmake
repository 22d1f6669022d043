# FBMR_GIT_COMMIT: the commit of the source tree (12 hex digits), read when CMake configures;
# "unknown" when git is missing or the source tree is not the top of a git checkout (an unpacked
# archive inside some other repository must not report that repository's commit). The configure
# step re-runs when HEAD or its branch moves, so a rebuild after a commit reports the new one.
set(FBMR_GIT_COMMIT "unknown")
find_package(Git QUIET)
if(GIT_FOUND)
  execute_process(COMMAND ${GIT_EXECUTABLE} rev-parse --show-toplevel --short=12 HEAD
                  WORKING_DIRECTORY ${PROJECT_SOURCE_DIR}
                  OUTPUT_VARIABLE _fbmr_git_out RESULT_VARIABLE _fbmr_git_rc
                  OUTPUT_STRIP_TRAILING_WHITESPACE ERROR_QUIET)
  if(_fbmr_git_rc EQUAL 0)
    string(REPLACE "\n" ";" _fbmr_git_lines "${_fbmr_git_out}")
    list(GET _fbmr_git_lines 0 _fbmr_git_top)
    list(GET _fbmr_git_lines 1 _fbmr_git_commit)
    file(REAL_PATH "${_fbmr_git_top}" _fbmr_git_top)
    file(REAL_PATH "${PROJECT_SOURCE_DIR}" _fbmr_source_top)
    if(_fbmr_git_top STREQUAL _fbmr_source_top)
      set(FBMR_GIT_COMMIT "${_fbmr_git_commit}")
      execute_process(COMMAND ${GIT_EXECUTABLE} rev-parse --path-format=absolute --git-path HEAD
                              --git-path packed-refs --symbolic-full-name HEAD
                      WORKING_DIRECTORY ${PROJECT_SOURCE_DIR}
                      OUTPUT_VARIABLE _fbmr_git_paths OUTPUT_STRIP_TRAILING_WHITESPACE ERROR_QUIET)
      string(REPLACE "\n" ";" _fbmr_git_paths "${_fbmr_git_paths}")
      list(LENGTH _fbmr_git_paths _fbmr_git_n)
      if(_fbmr_git_n EQUAL 3)
        list(GET _fbmr_git_paths 2 _fbmr_git_ref)
        list(REMOVE_AT _fbmr_git_paths 2)
        execute_process(COMMAND ${GIT_EXECUTABLE} rev-parse --path-format=absolute --git-path "${_fbmr_git_ref}"
                        WORKING_DIRECTORY ${PROJECT_SOURCE_DIR}
                        OUTPUT_VARIABLE _fbmr_git_ref_path OUTPUT_STRIP_TRAILING_WHITESPACE ERROR_QUIET)
        list(APPEND _fbmr_git_paths "${_fbmr_git_ref_path}")
      endif()
      foreach(_fbmr_path IN LISTS _fbmr_git_paths)
        if(EXISTS "${_fbmr_path}")
          set_property(DIRECTORY APPEND PROPERTY CMAKE_CONFIGURE_DEPENDS "${_fbmr_path}")
        endif()
      endforeach()
    endif()
  endif()
endif()
message(STATUS "fluidbed-mr ${PROJECT_VERSION}, git commit ${FBMR_GIT_COMMIT}")
