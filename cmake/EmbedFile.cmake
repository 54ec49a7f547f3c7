# cmake -DIN=FILE -DOUT=HEADER -DNAME=SYMBOL -P EmbedFile.cmake: writes HEADER holding FILE's bytes
# as `constexpr unsigned char SYMBOL[]` (no terminating zero), for files embedded at build time.
file(READ "${IN}" hex HEX)
string(REGEX REPLACE "([0-9a-f][0-9a-f])" "0x\\1," bytes "${hex}")
string(REGEX REPLACE "((0x..,){32})" "\\1\n" bytes "${bytes}")
get_filename_component(name "${IN}" NAME)
file(WRITE "${OUT}.tmp" "// Generated at build time from ${name}: do not edit.\n#pragma once\n"
                        "constexpr unsigned char ${NAME}[] = {\n${bytes}\n};\n")
file(COPY_FILE "${OUT}.tmp" "${OUT}" ONLY_IF_DIFFERENT)
file(REMOVE "${OUT}.tmp")
