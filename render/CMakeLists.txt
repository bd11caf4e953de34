# The render part is built here once it exists (see the open issues).
