# server/: the closed loop (mission/) first; the HTTP server and the store build on it.
add_subdirectory(mission)
