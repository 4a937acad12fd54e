# cmake -DBINARY=FILE -DSYMBOL=NAME -P check_exported_symbol.cmake: fails unless FILE's dynamic
# symbol table defines the function NAME (exports it to the shared libraries it loads).
if(NOT BINARY OR NOT SYMBOL)
  message(FATAL_ERROR "usage: cmake -DBINARY=FILE -DSYMBOL=NAME -P check_exported_symbol.cmake")
endif()
execute_process(COMMAND readelf --dyn-syms --wide ${BINARY} OUTPUT_VARIABLE symbols
                RESULT_VARIABLE status)
if(NOT status EQUAL 0)
  message(FATAL_ERROR "readelf --dyn-syms ${BINARY} failed (${status})")
endif()
# A definition has a section index; an import has UND (and a version, syscall@GLIBC_2.2.5).
if(NOT symbols MATCHES "FUNC +GLOBAL +DEFAULT +[0-9]+ +${SYMBOL}\n")
  message(FATAL_ERROR "${BINARY} does not export ${SYMBOL}(): its dynamic symbols define no "
                      "function of that name")
endif()
message(STATUS "${BINARY} exports ${SYMBOL}()")
