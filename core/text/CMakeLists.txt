# Number formatting for messages and reports (header only): the one thing
# every part that writes text shares.
usvtune_library(usvtune_text EXPORT text
  HEADERS number_text.h)
