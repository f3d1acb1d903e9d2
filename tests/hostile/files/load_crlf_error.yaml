# CRLF line ends
blocks:
  drive: {type: Nope}
