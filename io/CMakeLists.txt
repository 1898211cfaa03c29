# rlnav::io — file plumbing shared by every module: located input errors, a strict CSV reader and
# writer, and atomic file output. No third-party dependency.
rlnav_add_module(io)
