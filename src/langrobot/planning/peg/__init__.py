"""The grammar notation: a PEG engine over tokens (``engine``) and the cursor it runs on (``cursor``); no English."""
