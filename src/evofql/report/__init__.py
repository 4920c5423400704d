"""The report of a reproduction (``evofql report DIR``): one self-contained HTML page."""
