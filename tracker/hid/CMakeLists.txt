# riftlab_hid: the only code that touches hidapi and threads (reader thread, queue, keep-alive).
