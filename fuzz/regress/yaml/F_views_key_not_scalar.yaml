F? [a]
: 1
views: []
