# Text primitives below everything that simulates: input errors with file and line, reading small
# text files, trimming, splitting, CSV lines, number parsing (namespace rotorftc::text).
rotorftc_module(NAME text SOURCES text_file.cpp csv.cpp format.cpp atomic_file.cpp)
