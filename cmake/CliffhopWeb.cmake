# The web pages cliffhop writes (`cliffhop simulate --html`, ...): JavaScript bundles built from
# apps/cliffhop/web with npm and esbuild at build time and embedded into the binary, so that a
# page the command writes is one self-contained file and the command needs no files beside it.
#
#   cliffhop_web_assets(TARGET <target> SOURCE_DIR <dir>
#                       BUNDLES <name>...   # <dir>/src/<name>.js -> bundle "<name>.js"
#                       FILES <file>...)    # <dir>/<file> embedded as it is (HTML templates)
#
# adds to <target> a generated source that defines cliffhop::app::webAsset (web_assets.hpp):
# webAsset("replay.js") is the minified bundle of src/replay.js with everything it imports from
# node_modules, webAsset("replay.html") the template. Steps, each rerun only when its inputs
# change: `npm ci` of <dir>/package-lock.json into <build>/web/node_modules (never into the
# source tree), esbuild per bundle (inputs: every file under <dir>/src), the embedding.
#
# Sets CLIFFHOP_NODE_EXECUTABLE and CLIFFHOP_WEB_NODE_MODULES (cache, internal) for the browser
# tests, which take playwright-core from the same node_modules.

function(_cliffhop_find_node)
  find_program(CLIFFHOP_NODE_EXECUTABLE NAMES node nodejs
    DOC "Node.js, to build cliffhop's web pages")
  find_program(CLIFFHOP_NPM_EXECUTABLE NAMES npm DOC "npm, to build cliffhop's web pages")
  if(NOT CLIFFHOP_NODE_EXECUTABLE OR NOT CLIFFHOP_NPM_EXECUTABLE)
    message(FATAL_ERROR
      "cliffhop builds its web pages (simulate --html) with Node.js and npm, and one is "
      "missing: node='${CLIFFHOP_NODE_EXECUTABLE}', npm='${CLIFFHOP_NPM_EXECUTABLE}'. "
      "Install them (Debian: apt-get install nodejs npm, or scripts/install-deps), or configure "
      "with -DCLIFFHOP_BUILD_APPS=OFF.")
  endif()
  execute_process(COMMAND "${CLIFFHOP_NODE_EXECUTABLE}" --version
    OUTPUT_VARIABLE _v OUTPUT_STRIP_TRAILING_WHITESPACE RESULT_VARIABLE _rc)
  string(REGEX MATCH "^v([0-9]+)" _major "${_v}")
  if(NOT _rc EQUAL 0 OR CMAKE_MATCH_1 LESS 18)
    message(FATAL_ERROR
      "cliffhop's web pages need Node.js 18 or newer; ${CLIFFHOP_NODE_EXECUTABLE} is '${_v}'.")
  endif()
  message(STATUS "Node.js ${_v} for the web pages: ${CLIFFHOP_NODE_EXECUTABLE}")
endfunction()

function(cliffhop_web_assets)
  cmake_parse_arguments(W "" "TARGET;SOURCE_DIR" "BUNDLES;FILES" ${ARGN})
  _cliffhop_find_node()
  set(web ${CMAKE_BINARY_DIR}/web)
  set(modules ${web}/node_modules)
  set(CLIFFHOP_WEB_NODE_MODULES ${modules} CACHE INTERNAL "node_modules of the web pages")

  # npm ci from the lockfile, rerun when package.json or the lockfile changes. Install scripts
  # are off: nothing is downloaded beyond the locked packages (esbuild's binary comes as its
  # @esbuild/<platform> package).
  set(npm_stamp ${web}/npm-ci.stamp)
  add_custom_command(OUTPUT ${npm_stamp}
    COMMAND ${CMAKE_COMMAND} -E make_directory ${web}
    COMMAND ${CMAKE_COMMAND} -E copy_if_different
      ${W_SOURCE_DIR}/package.json ${W_SOURCE_DIR}/package-lock.json ${web}
    COMMAND ${CMAKE_COMMAND} -E chdir ${web}
      ${CLIFFHOP_NPM_EXECUTABLE} ci --ignore-scripts --no-audit --no-fund --loglevel=error
    COMMAND ${CMAKE_COMMAND} -E touch ${npm_stamp}
    DEPENDS ${W_SOURCE_DIR}/package.json ${W_SOURCE_DIR}/package-lock.json
    COMMENT "npm ci: the web pages' packages into ${modules}"
    VERBATIM)

  file(GLOB_RECURSE sources CONFIGURE_DEPENDS ${W_SOURCE_DIR}/src/*)
  set(embed_args)
  set(embed_deps)
  foreach(name IN LISTS W_BUNDLES)
    set(out ${web}/dist/${name}.js)
    # NODE_PATH: the sources live in the source tree, their packages in the build tree.
    add_custom_command(OUTPUT ${out}
      COMMAND ${CMAKE_COMMAND} -E env NODE_PATH=${modules}
        ${CLIFFHOP_NODE_EXECUTABLE} ${modules}/esbuild/bin/esbuild
        ${W_SOURCE_DIR}/src/${name}.js --bundle --minify --format=iife --target=es2020
        --log-level=warning --outfile=${out}
      DEPENDS ${sources} ${npm_stamp}
      COMMENT "esbuild: web bundle ${name}.js"
      VERBATIM)
    list(APPEND embed_args ${name}.js=${out})
    list(APPEND embed_deps ${out})
  endforeach()
  foreach(file IN LISTS W_FILES)
    list(APPEND embed_args ${file}=${W_SOURCE_DIR}/${file})
    list(APPEND embed_deps ${W_SOURCE_DIR}/${file})
  endforeach()

  set(generated ${web}/web_assets.cpp)
  add_custom_command(OUTPUT ${generated}
    COMMAND ${CLIFFHOP_NODE_EXECUTABLE} ${W_SOURCE_DIR}/tools/embed.mjs ${generated} ${embed_args}
    DEPENDS ${embed_deps} ${W_SOURCE_DIR}/tools/embed.mjs
    COMMENT "Embedding the web assets into ${generated}"
    VERBATIM)
  target_sources(${W_TARGET} PRIVATE ${generated})
endfunction()
